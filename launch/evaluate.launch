<!-- The fixed episodes of a world with the deterministic policy, recorded to one bag:
       roslaunch drl_nav evaluate.launch policy:=<run dir or checkpoint> world:=sparse
     Score it with rosrun drl_nav evaluate_bag, giving the bag and an output folder. -->
<launch>
  <arg name="loopback" default="true" doc="every node's sockets on 127.0.0.1 only (README, Security)"/>
  <env if="$(arg loopback)" name="LD_PRELOAD" value="libdrl_nav_loopback.so"/>
  <arg name="policy" default="$(find drl_nav)/results/grids/rest/sac_dense_s1" doc="a run directory (its selected agent), a checkpoint, astar_dwa: the classical baseline, or astar_dwa_tracked: its velocity-aware variant (movers tracked in the scan)"/>
  <arg name="world" default="sparse" doc="a name in worlds/ or a path to an SDF file"/>
  <arg name="world_strict" default="false" doc="true: every element of the world the simulator skips (a mesh it cannot read, an unsupported geometry, a model that is not static) stops it with the list; false: each is a warning naming the file, model and element"/>
  <arg name="episodes" default="64" doc="how many fixed episodes, from first:="/>
  <arg name="first" default="0" doc="index of the first episode run"/>
  <arg name="max_steps" default="500" doc="an episode's step limit (the thesis code's max_ep)"/>
  <arg name="bag" default="$(eval env('PWD') + '/evaluation_' + arg('world').rstrip('/').split('/')[-1].replace('.sdf', '') + '.bag')" doc="the bag recorded: evaluation_&lt;world&gt;.bag in the current folder (world:= a path: its file's name without .sdf); never replaced"/>
  <arg name="reward" default="dense" doc="the yardstick reward summed per episode for every policy, by config/rewards.yaml's coefficients; each learned policy's own training reward (its run's reward and coefficients) is summed beside it"/>
  <arg name="guidance" default="" doc="direct | path: the goal along the plan on the map; empty: as the run trained"/>
  <arg name="state_source" default="" doc="scan | cloud: the state's sectors (and /scan, which the mapper and so A*+DWA read) from the planar scan or the projected cloud; empty: as the run trained (the baseline: scan)"/>
  <arg name="baseline_config" default="$(find drl_nav)/config/baseline.yaml" doc="astar_dwa and astar_dwa_tracked, guidance:=path"/>
  <arg name="states" default="" doc="a CSV path: every step's state, action and command (empty: none)"/>

  <arg name="perturb" default="" doc="a domain randomisation file (config/perturb.yaml: ranges drawn per episode from its seed); empty: none"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="drl_nav" type="sim_node" name="sim" required="true">
    <rosparam command="load" file="$(find drl_nav)/config/sim.yaml"/>
    <rosparam if="$(eval arg('perturb') != '')" command="load" file="$(arg perturb)" ns="perturb"/>
    <param name="world" value="$(arg world)"/>
    <param name="world_strict" value="$(arg world_strict)"/>
    <param name="lockstep" value="true"/>
    <param name="lidar/publish_cloud" value="false"/>
  </node>
  <!-- A /map every 5 s of sim time keeps the bag of 64 episodes small. -->
  <include file="$(find drl_nav)/launch/mapping.launch">
    <arg name="loopback" value="$(arg loopback)"/>
    <arg name="octomap" value="false"/>
    <arg name="map_publish_interval" value="5.0"/>
  </include>
  <node pkg="drl_nav" type="evaluate" name="evaluator" output="screen" required="true">
    <param name="policy" value="$(arg policy)"/>
    <param name="world" value="$(arg world)"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="first" value="$(arg first)"/>
    <param name="max_steps" value="$(arg max_steps)"/>
    <param name="reward" value="$(arg reward)"/>
    <param name="guidance" value="$(arg guidance)"/>
    <param name="state_source" value="$(arg state_source)"/>
    <param name="baseline_config" value="$(arg baseline_config)"/>
    <param name="states" value="$(arg states)"/>
    <param name="bag" value="$(arg bag)"/>  <!-- recorded by the evaluator; an existing bag is never replaced -->
  </node>
</launch>
