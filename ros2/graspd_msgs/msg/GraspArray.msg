# graspd's answer to one depth image: grasps best first, or why there are none.

uint8 STATUS_OK=0
uint8 STATUS_INVALID_INPUT=1     # the image (or its camera_info or transform) could not be used
uint8 STATUS_UNAVAILABLE=2       # graspd is not ready or overloaded (also: a newer image of the same
                                 # camera replaced it before graspd could serve it; message says so)
uint8 STATUS_WORKER_FAILED=3     # a graspd worker died while it held the image
uint8 STATUS_TIMEOUT=4           # no answer within graspd's request timeout
uint8 STATUS_INTERNAL_ERROR=5

std_msgs/Header header           # stamp of the image answered; frame_id = the robot base frame
uint8 status
string message                   # empty when status is STATUS_OK
graspd_msgs/Grasp[] grasps       # best first; empty when none was found or status is not OK
