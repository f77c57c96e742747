# The reproduction (make retrain-thesis-method): the thesis's method (the true goal, the train world,
# config/rewards.yaml) at config/train.yaml's budget, two at a time (about 12 hours on 2 cores).
jobs: 2
# The thesis's two test worlds, and its third condition (narrow corridors and local minima), which the committed runs
# met after they were finished (make evaluate-corridors), nothing chosen after it.
test_worlds: [sparse, cluttered, corridors]
report:
  out: docs/results_thesis_method.md
  notes: docs/results_thesis_method_notes.md
  title: "Results by the thesis's method: nine algorithm × reward combinations and a classical baseline"
