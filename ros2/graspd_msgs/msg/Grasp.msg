# One parallel-jaw grasp in the GP-net grasp frame: origin at the TCP (centre between the fingers),
# x = closing axis from the visible contact towards the other contact, z = approach direction,
# y = z cross x. Expressed in the frame of the GraspArray's header (the robot base frame).

geometry_msgs/Pose pose       # TCP pose
float64 width                 # opening between the contacts, metres
float64 confidence            # [0, 1]
geometry_msgs/Point contact   # the visible contact point
uint32 pixel_u                # its pixel in the depth image (column)
uint32 pixel_v                # (row)
bool collision_free           # checked against the collision map of the image
