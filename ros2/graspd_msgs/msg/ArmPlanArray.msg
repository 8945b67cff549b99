# graspd's arm plans for the best grasps of one depth image (published before its GraspArray, whose
# grasps are ranked reachable first).

std_msgs/Header header           # stamp of the image answered; frame_id = the robot base frame
string robot                     # the robot description planned for
string[] joint_names             # the planning group's joints
float64[] start                  # the posture planned from (the joint state, or the home posture)
graspd_msgs/ArmPlan[] plans      # one per grasp planned
