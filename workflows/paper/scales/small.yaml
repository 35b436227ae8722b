# Scale `small`: the reduced-scale reproduction (the `small` preset: 100 x 5 mm, 15 + 15 mm layers,
# with the gas), aimed at <= 2 h on 2 cores.
scale: small
about: "the small preset (100 / 200 mm wide, 5 mm deep, 15 + 15 mm layers, gas on), 3 seeds"
simulate:
  preset: small
  config: null
  set: {}
widths:
  narrow: {width_m: 0.1, paper_mm: 200}
  wide: {width_m: 0.2, paper_mm: 400}
friction: [0.0, 0.1, 0.3]
restitution: [0.06, 0.3, 0.98]
seeds: [1, 2, 3]
# ~6k particles at 100 mm (docs/generator.md), ~12k at 200 mm: 658 B each plus the gas grid and
# the process. One thread per run: a sweep's parallelism is across its 18 runs (two at once on 2
# cores), which keeps every core busy without OpenMP barriers; on a shared machine a 2-thread run
# whose threads do not get a core each slows 10-15x (measured 2026-12-22: 38 steps/s at 200 mm
# beside three builds, against ~600 quiet). ~1.1e7 particle-steps/s on one quiet core: 3 s take
# ~1.5 min at 100 mm and ~3 min at 200 mm; the limits allow 5x that for a loaded node.
resources:
  narrow: {threads: 1, mem_mb: 1000, runtime_min: 10}
  wide: {threads: 1, mem_mb: 1500, runtime_min: 20}
dumps_args: []
render_args: ["--px-per-mm", "4"]
images_args: ["--px-per-mm", "4"]
