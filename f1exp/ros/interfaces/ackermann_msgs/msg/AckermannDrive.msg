# Driving command for a car-like vehicle using Ackermann steering (ackermann_msgs 2.x layout).
float32 steering_angle           # desired virtual angle (radians), positive to the left
float32 steering_angle_velocity  # desired rate of change (radians/s), 0: as fast as possible
float32 speed                    # desired forward speed (m/s)
float32 acceleration             # desired acceleration (m/s^2), 0: as fast as possible
float32 jerk                     # desired jerk (m/s^3), 0: as fast as possible
