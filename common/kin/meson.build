# hx_kin: vectors and rotations, the arm's kinematics and composite mass properties,
# Gauss-Legendre quadrature of solids (the independent check of those mass properties).
hx_kin = static_library('hx_kin', 'hx_math.c', 'hx_arm.c', 'hx_quad.c', dependencies : m_dep)
hx_kin_dep = declare_dependency(link_with : hx_kin, include_directories : '.',
  dependencies : m_dep)
