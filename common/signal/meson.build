# hx_signal: signals of time: prescribed trajectories (references, joint motions) and the
# step-response figures of a recorded signal.
hx_signal = static_library('hx_signal', 'hx_traj.c', 'hx_metrics.c', dependencies : hx_kin_dep)
hx_signal_dep = declare_dependency(link_with : hx_signal, include_directories : '.',
  dependencies : hx_kin_dep)
