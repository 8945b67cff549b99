# The arm's motion for one grasp of a GraspArray (graspd's planner.arm): whether the arm reaches it,
# why not, and the three trajectories a controller follows. Each trajectory is timed from its own
# start and starts and ends at rest; the gripper closes between the approach and the lift.

uint8 STATUS_PLANNED=0
uint8 STATUS_START_INVALID=1     # the start posture leaves the joint limits or touches something
uint8 STATUS_OUT_OF_REACH=2      # the grasp is farther from the arm's root than it can stretch
uint8 STATUS_NO_IK=3             # no joint positions put the gripper at the grasp pose
uint8 STATUS_GRASP_COLLIDES=4    # every posture found at the grasp touches something
uint8 STATUS_APPROACH_BLOCKED=5  # the straight approach from the pre-grasp pose is blocked or lost
uint8 STATUS_LIFT_BLOCKED=6      # the straight lift is
uint8 STATUS_NO_PATH=7           # no collision-free path to the pre-grasp posture in the time budget

uint32 grasp_index               # into the GraspArray of the same image (header stamp)
uint8 status
string reason                    # why not, for a person; empty when planned
trajectory_msgs/JointTrajectory to_pregrasp  # planned: from the start posture to the pre-grasp pose
trajectory_msgs/JointTrajectory approach     # straight to the grasp
trajectory_msgs/JointTrajectory lift         # straight up with the object
float64 planning_ms
