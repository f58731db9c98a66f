"""Embedded PX4-compatible vehicle simulator for FM-Planner.

Pure modules (no sockets, no rclpy): :mod:`.px4_model` (modes, arming, failsafes),
:mod:`.dynamics` (point-mass quadrotor with a PX4-like cascaded controller),
:mod:`.ground_truth` (collision/arrival judgement). :mod:`.mavlink_server` is the UDP
MAVLink 2 link and :mod:`.vehicle` the process that ties them together.
"""
