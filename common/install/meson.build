# hx_install: the build's version and commit (vcs_tag: baked at build time, never a path) and
# where its installed or build-tree files are, found from the running executable.
hx_version_c = vcs_tag(input : configure_file(input : 'hx_version.c.in',
    output : 'hx_version.c.vcs', configuration : {'HX_VERSION' : meson.project_version(),
                                                  'HX_COMMIT' : '@VCS_TAG@'}),
  output : 'hx_version.c',
  command : ['git', '-C', meson.project_source_root(), 'describe', '--always', '--dirty',
             '--abbrev=40', '--match', 'no-tag-matches-this'],
  fallback : 'unknown')
hx_install_lib = static_library('hx_install', 'hx_install.c', hx_version_c,
  include_directories : '.',
  c_args : ['-DHX_BINDIR="' + get_option('bindir') + '"',
            '-DHX_LIBEXECDIR="' + get_option('libexecdir') + '"',
            '-DHX_DATADIR="' + get_option('datadir') + '"'])
hx_install_dep = declare_dependency(link_with : hx_install_lib, include_directories : '.')
