# The model library: pure C, no DDS. One static library per layer, so that a
# test links only what it exercises; hxcommon_dep carries them all.
inc_common = include_directories('.')

hx_kin = static_library('hx_kin', 'hx_math.c', 'hx_arm.c', 'hx_quad.c',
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

# The participants' step logic (plant, arm, controller, logger's files), the checks of the
# samples they take (hx_validate) and the in-process runner over them: what the services in
# services/ adapt to DDS.
hx_sim = static_library('hx_sim', 'hx_msg.c', 'hx_plantsim.c', 'hx_armsim.c', 'hx_ctlsim.c',
  'hx_records.c', 'hx_cosim.c', 'hx_validate.c',
  dependencies : hx_scen_dep)
hx_sim_dep = declare_dependency(link_with : hx_sim, include_directories : inc_common,
  dependencies : hx_scen_dep)

# Identification: compound-pendulum inertia, and geometry fitted to mass-property tables.
hx_ident = static_library('hx_ident', 'hx_pendulum.c', 'hx_fit.c',
  dependencies : hx_kin_dep)
hx_ident_dep = declare_dependency(link_with : hx_ident, include_directories : inc_common,
  dependencies : hx_kin_dep)

# Swappable controllers: control allocation, the cascade controller, scripted open-loop inputs.
hx_ctl2 = static_library('hx_ctl2', 'hx_alloc.c', 'hx_cascade.c', 'hx_cascade_cfg.c', 'hx_openloop.c',
  dependencies : [hx_scen_dep, fyaml_dep])
hx_ctl2_dep = declare_dependency(link_with : hx_ctl2, include_directories : inc_common,
  dependencies : [hx_scen_dep, fyaml_dep])

# Ziegler-Nichols closed-loop tuning over the in-process step functions.
hx_tune = static_library('hx_tune', 'hx_tune.c', dependencies : hx_sim_dep)
hx_tune_dep = declare_dependency(link_with : hx_tune, include_directories : inc_common,
  dependencies : hx_sim_dep)

hxcommon_dep = declare_dependency(dependencies : [hx_kin_dep, hx_model_dep, hx_ctl_dep, hx_scen_dep,
  hx_sim_dep, hx_ident_dep, hx_ctl2_dep, hx_tune_dep])
