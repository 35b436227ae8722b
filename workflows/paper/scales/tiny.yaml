# Scale `tiny`: every rule in minutes on 2 cores, for CI (the mechanics, not the science).
scale: tiny
about: "every rule on a 12 / 24 mm DEM-only bed, 4 ms each: minutes on 2 cores (CI)"
simulate:
  preset: small
  config: tiny.toml          # relative to workflows/paper/scales/
  set: {}
# The paper's two widths l_x = 200 and 400 mm, as this scale builds them (container.width_m).
widths:
  narrow: {width_m: 0.012, paper_mm: 200}
  wide: {width_m: 0.024, paper_mm: 400}
friction: [0.0, 0.1, 0.3]        # Fig. 8a, at the wide width
restitution: [0.06, 0.3, 0.98]   # Fig. 10, at the wide width
seeds: [1, 2]
# Per run: threads and memory/time for a scheduler. A tiny bed is ~600 particles: the
# generator's 658 B per particle (docs/performance.md) is nothing beside the process itself.
resources:
  narrow: {threads: 1, mem_mb: 300, runtime_min: 5}
  wide: {threads: 1, mem_mb: 300, runtime_min: 5}
dumps_args: ["--render-px-per-mm", "8", "--wall-px", "4"]
render_args: ["--px-per-mm", "8"]
images_args: ["--px-per-mm", "8"]
