#ol
robot: .