# hx_model: rotors and mixer, the vehicle's equations of motion with the arm's coupling,
# and the plant integrators (CVODE, RK4).
hx_model = static_library('hx_model', 'hx_rotor.c', 'hx_dyn.c', 'hx_integ.c', 'hx_wind.c',
  dependencies : [hx_kin_dep, sundials_dep])
hx_model_dep = declare_dependency(link_with : hx_model, include_directories : '.',
  dependencies : [hx_kin_dep, sundials_dep])
