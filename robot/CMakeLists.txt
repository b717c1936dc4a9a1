# The robot on top of sim/: parameters, encoders, odometry, kinematics, waypoint follower and
# the Robot facade. No Bullet type reaches this folder.
totalsim_component(totalsim_robot
  SOURCES robot_params.cpp robot.cpp wheel_encoder.cpp odometry.cpp diff_drive_kinematics.cpp
          waypoint_follower.cpp
  DEPS totalsim_sim totalsim_core Eigen3::Eigen)
