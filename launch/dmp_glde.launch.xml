<?xml version="1.0"?>
<!-- Trainer and executor with the installed parameter files:
       ros2 launch dmp_glde_ros dmp_glde.launch.xml
       ros2 launch dmp_glde_ros dmp_glde.launch.xml rate_hz:=500.0
     Then: ros2 service call /trainer/train std_srvs/srv/Trigger
           ros2 service call /executor/execute std_srvs/srv/Trigger
     Topics not set here (output_topic, state_topic) keep executor.yaml's '' default, which
     follows the model: joint models stream to /joint_trajectory_controller/joint_trajectory,
     Cartesian ones to /executor/pose_setpoint. Set them in your own executor_params file. -->
<launch>
  <arg name="trainer_params" default="$(find-pkg-share dmp_glde_ros)/config/trainer.yaml"
       description="parameter file of the trainer"/>
  <arg name="executor_params" default="$(find-pkg-share dmp_glde_ros)/config/executor.yaml"
       description="parameter file of the executor"/>
  <arg name="rate_hz" default="100.0" description="executor control rate, Hz"/>

  <node pkg="dmp_glde_ros" exec="trainer" name="trainer" output="screen">
    <param from="$(var trainer_params)"/>
  </node>

  <node pkg="dmp_glde_ros" exec="executor" name="executor" output="screen">
    <param from="$(var executor_params)"/>
    <param name="rate_hz" value="$(var rate_hz)"/>
  </node>
</launch>
