# Training for the real world (issue 40.3): the shipped grid's SAC-Dense (path guidance, config/train_guided.yaml,
# config/rewards_guided.yaml, train_doors_near, 150,000 steps, 3 seeds) trained under config/perturb.yaml's domain
# randomisation, drawn per episode from its seed. Picked on the unperturbed validation worlds, as the shipped runs
# were; tested once on the two test worlds as they are and under the same randomisation ("<world>+perturb"),
# beside the shipped runs evaluated there too (rosrun drl_nav experiments evaluate --runs results/grids/rest
# --only sac_dense_s0 ... --test-worlds sparse+perturb cluttered+perturb): the 2 x 2 of docs/results_randomised.md.
combinations: [sac-dense]
steps: 150000
jobs: 2
world: train_doors_near
guidance: path
train_config: config/train_guided.yaml
rewards_config: config/rewards_guided.yaml
perturb: config/perturb.yaml
# The thesis's third condition (narrow corridors and local minima), which the committed runs met after they were
# finished (make evaluate-corridors), nothing chosen after it.
test_worlds: [sparse, cluttered, sparse+perturb, cluttered+perturb, corridors]
validation_worlds: [validation, validation_open]
report:
  out: docs/results_randomised.md
  notes: docs/results_randomised_notes.md
  title: "Domain randomisation: SAC-Dense trained under config/perturb.yaml beside the shipped runs, perturbed and not"
  compare: [rest]
