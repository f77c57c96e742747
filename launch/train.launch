<!-- Simulator, mapper and trainer, in lockstep:
       roslaunch drl_nav train.launch algorithm:=sac reward:=dense seed:=0
     Ctrl-C leaves a loadable checkpoint in the run directory; resume:=<run dir> continues it. -->
<launch>
  <arg name="loopback" default="true" doc="every node's sockets on 127.0.0.1 only (README, Security)"/>
  <env if="$(arg loopback)" name="LD_PRELOAD" value="libdrl_nav_loopback.so"/>
  <arg name="algorithm" default="sac" doc="sac | td3 | ddpg"/>
  <arg name="reward" default="dense" doc="sparse | slam | dense"/>
  <arg name="seed" default="0" doc="the run's seed: the agent's initialisation, exploration and the simulator's draws"/>
  <arg name="steps" default="0" doc="total env steps; 0: config/train.yaml's"/>
  <arg name="run_dir" default="" doc="default: ./runs/&lt;algorithm&gt;_&lt;reward&gt;_s&lt;seed&gt;_&lt;time&gt;"/>
  <arg name="resume" default="" doc="a run directory to continue"/>
  <arg name="device" default="cpu" doc="the learner's torch device: cpu, or cuda (cuda:N) where torch here has one; the simulator stays on the CPU"/>
  <arg name="world" default="train" doc="the training world: a name in worlds/ or a path to an SDF file"/>
  <arg name="world_strict" default="false" doc="true: every element of the world the simulator skips (a mesh it cannot read, an unsupported geometry, a model that is not static) stops it with the list; false: each is a warning naming the file, model and element"/>
  <arg name="config" default="$(find drl_nav)/config/train.yaml" doc="the training configuration, or a file of the fields it changes"/>
  <arg name="rewards" default="$(find drl_nav)/config/rewards.yaml" doc="the reward coefficients, or a file of those it changes"/>
  <arg name="guidance" default="direct" doc="direct: the thesis's state; path: its goal moved onto the global plan on the mapper's grid (config/baseline.yaml's planner). A resumed run keeps its own"/>
  <arg name="mapping" default="$(eval arg('reward') != 'sparse' or arg('guidance') == 'path')" doc="start the mapper: the SLAM and dense rewards read its information gain and the path guide its map; the sparse reward alone needs none. true starts it anyway (for rviz)"/>

  <arg name="perturb" default="" doc="a domain randomisation file (config/perturb.yaml: ranges drawn per episode from its seed); empty: none"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="drl_nav" type="sim_node" name="sim" required="true">
    <rosparam command="load" file="$(find drl_nav)/config/sim.yaml"/>
    <rosparam if="$(eval arg('perturb') != '')" command="load" file="$(arg perturb)" ns="perturb"/>
    <param name="world" value="$(arg world)"/>
    <param name="world_strict" value="$(arg world_strict)"/>
    <param name="lockstep" value="true"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lidar/publish_cloud" value="false"/>  <!-- the state needs the planar scan only -->
  </node>
  <include if="$(arg mapping)" file="$(find drl_nav)/launch/mapping.launch">
    <arg name="loopback" value="$(arg loopback)"/>
    <arg name="octomap" value="false"/>
  </include>
  <node pkg="drl_nav" type="train" name="trainer" output="screen" required="true">
    <param name="algorithm" value="$(arg algorithm)"/>
    <param name="reward" value="$(arg reward)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="steps" value="$(arg steps)"/>
    <param name="run_dir" value="$(arg run_dir)"/>
    <param name="resume" value="$(arg resume)"/>
    <param name="device" value="$(arg device)"/>
    <param name="world" value="$(arg world)"/>
    <param name="config" value="$(arg config)"/>
    <param name="rewards" value="$(arg rewards)"/>
    <param name="guidance" value="$(arg guidance)"/>
  </node>
</launch>
