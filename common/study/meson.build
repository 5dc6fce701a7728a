# hx_study: studies over runs: Ziegler-Nichols tuning in process, controller comparison figures.
hx_study = static_library('hx_study', 'hx_tune.c', 'hx_compare.c', dependencies : hx_cosim_dep)
hx_study_dep = declare_dependency(link_with : hx_study, include_directories : '.',
  dependencies : hx_cosim_dep)
