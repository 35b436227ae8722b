# Scale `paper`: the paper's sizes (Section 2B: 200 x 10 mm, 100 + 100 mm layers, in a 250 mm gas domain; the
# sweeps at l_x = 400 mm), 3 seeds per point: ~20 runs of 0.2-0.4 M particles, for a cluster.
scale: paper
about: "the paper preset at l_x = 200 and 400 mm, 3 seeds per point (a cluster: hours per run)"
simulate:
  preset: paper
  config: null
  set: {}
widths:
  narrow: {width_m: 0.2, paper_mm: 200}
  wide: {width_m: 0.4, paper_mm: 400}
friction: [0.0, 0.1, 0.3]
restitution: [0.06, 0.3, 0.98]
seeds: [1, 2, 3]
# ~194k particles at 200 mm, ~390k at 400 mm (issue 20); <= 1 KiB each (658 B measured) plus the
# gas; 1.2 h of DEM per 5 s on 2 threads at 200 mm plus the serial gas (docs/performance.md):
# 16 threads and a day's limit leave room for 7 s at 400 mm.
resources:
  narrow: {threads: 8, mem_mb: 4000, runtime_min: 720}
  wide: {threads: 16, mem_mb: 8000, runtime_min: 1440}
dumps_args: []
render_args: ["--px-per-mm", "4"]
images_args: ["--px-per-mm", "4"]
