# hx_fmt: numbers as text (printf's "%.17g" without printf's cost), below every other layer.
hx_fmt = static_library('hx_fmt', 'hx_fmt.c')
hx_fmt_dep = declare_dependency(link_with : hx_fmt, include_directories : '.')
