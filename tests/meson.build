subdir('common')

service_targets = []
foreach _, exe : service_exes
  service_targets += exe
endforeach

subdir('cli')
subdir('integration')
subdir('crash')
subdir('multihost')
subdir('security')
subdir('oracle')
subdir('container')
subdir('results')

# Benchmarks that print figures (tests/bench/); built, never run as tests.
executable('bench-validate', 'bench' / 'validate.c', dependencies : hx_ctl_dep)
executable('bench-fmt', 'bench' / 'fmt.c', dependencies : [hx_fmt_dep, m_dep])
executable('bench-rusage', 'bench' / 'rusage.c')
executable('bench-pingpong', 'bench' / 'pingpong.c', dependencies : svc_dep)
if mujoco_dep.found()
  executable('bench-rk4order', 'bench' / 'rk4order.c', dependencies : [mujoco_dep, m_dep])
endif
