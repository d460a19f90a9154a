# The robot interfaces and skills land with the robot issue.
