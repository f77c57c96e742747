<!-- Picks a finished run's policy among the agents its trainer kept at every evaluation, on the fixed
     episodes of two validation worlds (never the test worlds): `validation` (a partition with doors, a
     pocket, clutter) and `validation_open` (open space, isolated obstacles). The simulator loads one world,
     so run it once per world:
       roslaunch drl_nav validate.launch run_dir:=runs/experiments/sac_dense_s0 world:=validation
       roslaunch drl_nav validate.launch run_dir:=runs/experiments/sac_dense_s0 world:=validation_open
     (rosrun drl_nav experiments evaluate runs both). Each writes <run_dir>/validation/<world>.csv; the one
     that completes the worlds pools their episodes and writes <run_dir>/validation.csv and
     <run_dir>/selected.pt, which evaluate.launch then evaluates. Run again, a world judges only the agents it
     has not judged over as many episodes (by checkpoint digest), so an interrupted validation goes on where it
     stopped (<run_dir>/validation/<world>.partial.csv); delete <run_dir>/validation to judge all anew. -->
<launch>
  <arg name="loopback" default="true" doc="every node's sockets on 127.0.0.1 only (README, Security)"/>
  <env if="$(arg loopback)" name="LD_PRELOAD" value="libdrl_nav_loopback.so"/>
  <arg name="run_dir" doc="the run whose kept agents are judged (required)"/>
  <arg name="world" default="validation" doc="the world this launch judges the agents in"/>
  <arg name="world_strict" default="false" doc="true: every element of the world the simulator skips (a mesh it cannot read, an unsupported geometry, a model that is not static) stops it with the list; false: each is a warning naming the file, model and element"/>
  <arg name="worlds" default="validation validation_open" doc="the worlds whose episodes the pick pools"/>
  <arg name="from_step" default="50000" doc="earlier agents are not candidates"/>
  <arg name="max_steps" default="500" doc="an episode's step limit, as in training and evaluation"/>
  <arg name="episodes" default="0" doc="0: all 32 fixed episodes of the world"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="drl_nav" type="sim_node" name="sim" required="true">
    <rosparam command="load" file="$(find drl_nav)/config/sim.yaml"/>
    <param name="world" value="$(arg world)"/>
    <param name="world_strict" value="$(arg world_strict)"/>
    <param name="lockstep" value="true"/>
    <param name="lidar/publish_cloud" value="false"/>
  </node>
  <include file="$(find drl_nav)/launch/mapping.launch">
    <arg name="loopback" value="$(arg loopback)"/>
    <arg name="octomap" value="false"/>
  </include>
  <node pkg="drl_nav" type="validate" name="validator" output="screen" required="true">
    <param name="run_dir" value="$(arg run_dir)"/>
    <param name="world" value="$(arg world)"/>
    <param name="worlds" value="$(arg worlds)"/>
    <param name="from_step" value="$(arg from_step)"/>
    <param name="max_steps" value="$(arg max_steps)"/>
    <param name="episodes" value="$(arg episodes)"/>
  </node>
</launch>
