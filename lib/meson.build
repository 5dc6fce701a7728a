# libhexsim: the in-process runner (common/cosim) as a shared library with a small C API
# (hexsim.h), exporting that API only (libhexsim.map), and its pkg-config file.
libhexsim_map = meson.current_source_dir() / 'libhexsim.map'
libhexsim = shared_library('hexsim', 'libhexsim.c',
  dependencies : [hx_cosim_dep, hx_install_dep, fyaml_dep],
  link_args : ['-Wl,--version-script=' + libhexsim_map], link_depends : 'libhexsim.map',
  version : meson.project_version(), soversion : '1', install : true)
install_headers('hexsim.h')
libhexsim_dep = declare_dependency(link_with : libhexsim, include_directories : '.')
import('pkgconfig').generate(libhexsim, name : 'hexsim',
  description : 'hexsim co-simulation of a hexacopter carrying a robotic arm, run in process',
  filebase : 'hexsim')
