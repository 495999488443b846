# A time-stamped AckermannDrive command.
std_msgs/Header header
AckermannDrive drive
