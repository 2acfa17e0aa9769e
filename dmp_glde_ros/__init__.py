"""dmp_glde_ros: SCT Dynamical Movement Primitives with LDS optimization for ROS 2."""
__version__ = '0.1.0'
