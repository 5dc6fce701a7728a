# libFuzzer targets (only with -Dfuzz=true, which needs clang: see the top-level meson.build).
# Each is a test of the `fuzz` suite that fuzzes for fuzz_seconds from its seeds and fails on
# any crash, leak, timeout or sanitizer report (run.sh; docs/security.md, "Fuzzing"). They run
# from the project root, where the committed corpus directories are read (never written).
fuzz_seconds = '30'
fuzz_run = find_program('run.sh')
fuzz_link = ['-fsanitize=fuzzer']
src_root = meson.project_source_root()
fuzz_corpus = src_root / 'tests' / 'fuzz' / 'corpus'

# The scenario loader: from text, with --set settings, and the flatten round trip. Seeds: the
# shipped scenarios flattened at each run, the files as they are, the bad ones and the
# regression inputs.
fuzz_flatten = executable('fuzz_flatten', 'fuzz_flatten.c', dependencies : hx_scen_dep)
fuzz_scenario = executable('fuzz_scenario', 'fuzz_scenario.c', dependencies : hx_scen_dep,
  link_args : fuzz_link)
test('fuzz_scenario', fuzz_run, suite : 'fuzz', is_parallel : false, timeout : 300,
  args : [fuzz_scenario.full_path(), fuzz_seconds, meson.current_build_dir() / 'crashes-scenario',
          '--dict', files('scenario.dict'),
          '--seed', fuzz_flatten.full_path(), src_root / 'scenarios', '--',
          fuzz_corpus / 'scenario', src_root / 'scenarios', src_root / 'tests' / 'bad'],
  depends : [fuzz_scenario, fuzz_flatten], workdir : src_root)

# Sample validation, and the plant and controller behind it. Seeds: one valid sample of each
# kind, written at each run (they are in the host's struct layout), and the regression inputs.
fuzz_sample = executable('fuzz_sample', 'fuzz_sample.c', 'fuzz_world.c',
  dependencies : hx_ctl_dep, link_args : fuzz_link)
fuzz_sample_seeds = executable('fuzz_sample_seeds', 'fuzz_sample_seeds.c', 'fuzz_world.c',
  dependencies : hx_ctl_dep)
test('fuzz_sample', fuzz_run, suite : 'fuzz', is_parallel : false, timeout : 300,
  args : [fuzz_sample.full_path(), fuzz_seconds, meson.current_build_dir() / 'crashes-sample',
          '--seed', fuzz_sample_seeds.full_path(), '--', fuzz_corpus / 'sample'],
  depends : [fuzz_sample, fuzz_sample_seeds], workdir : src_root)
