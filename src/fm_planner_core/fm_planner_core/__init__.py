"""FM-Planner pure-Python core (never imports rclpy)."""
