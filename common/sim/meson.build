# hx_sim: the participants' step logic without DDS (plant, arm, the logger's files), the
# samples they exchange and the checks of every sample they take.
hx_sim = static_library('hx_sim', 'hx_msg.c', 'hx_plantsim.c', 'hx_armsim.c', 'hx_records.c',
  'hx_validate.c', dependencies : [hx_scen_dep, hx_install_dep, hx_fmt_dep])
hx_sim_dep = declare_dependency(link_with : hx_sim, include_directories : '.',
  dependencies : [hx_scen_dep, hx_install_dep, hx_fmt_dep])
