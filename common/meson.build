# The model library: pure C, no DDS. One static library per layer, so that a
# test links only what it exercises; hxcommon_dep carries them all.
inc_common = include_directories('.')

hx_kin = static_library('hx_kin', 'hx_math.c', 'hx_arm.c',
  dependencies : m_dep)
hx_kin_dep = declare_dependency(link_with : hx_kin, include_directories : inc_common,
  dependencies : m_dep)

hx_model = static_library('hx_model', 'hx_rotor.c', 'hx_dyn.c', 'hx_integ.c',
  dependencies : [hx_kin_dep, sundials_dep])
hx_model_dep = declare_dependency(link_with : hx_model, include_directories : inc_common,
  dependencies : [hx_kin_dep, sundials_dep])

hx_ctl = static_library('hx_ctl', 'hx_pid.c', 'hx_traj.c', 'hx_metrics.c',
  dependencies : m_dep)
hx_ctl_dep = declare_dependency(link_with : hx_ctl, include_directories : inc_common,
  dependencies : m_dep)

hx_scen = static_library('hx_scen', 'hx_scenario.c',
  dependencies : [hx_model_dep, hx_ctl_dep, fyaml_dep])
hx_scen_dep = declare_dependency(link_with : hx_scen, include_directories : inc_common,
  dependencies : [hx_model_dep, hx_ctl_dep, fyaml_dep])

hxcommon_dep = declare_dependency(dependencies : [hx_kin_dep, hx_model_dep, hx_ctl_dep, hx_scen_dep])
