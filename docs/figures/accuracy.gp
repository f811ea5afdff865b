# Error of the steady-state shear stress against wall time, one curve per
# knob (dt, error target, N) and reference point, from accuracy.dat written
# by worker/bench/bench_accuracy (docs/accuracy.md):
#   gnuplot -e "dat='docs/figures/accuracy.dat'; out='docs/figures/accuracy'" docs/figures/accuracy.gp
# Columns: phi rate knob value wall_s particle_steps strain sigma_rel_rms ...
if (!exists("dat")) dat = 'docs/figures/accuracy.dat'
if (!exists("out")) out = 'docs/figures/accuracy'
points = system("awk '!/^#/ {print $1\":\"$2}' ".dat." | sort -u | tr '\\n' ' '")
knobs = "dt target n"
set logscale xy
set xlabel "wall time per run (s, one core of the shared 2-core machine)"
set ylabel "rms relative error of sigma against the reference"
set key outside right top box
set grid
set format y "10^{%L}"
set style data linespoints
do for [fmt in "pngcairo svg"] {
  if (fmt eq "svg") { set terminal svg size 1100,620 enhanced font "Sans,12"; set output out.".svg" } \
  else { set terminal pngcairo size 1100,620 enhanced font "Sans,11"; set output out.".png" }
  # Colour says the knob, the point symbol says the reference point; each
  # curve is sorted by wall time.
  plot for [ip=1:words(points)] for [ik=1:words(knobs)] \
       sprintf("< awk -v p='%s' -v k='%s' '!/^#/ && $1\":\"$2==p && $3==k && $8>0 {print $5, $8, $4}' %s | sort -g", \
               word(points, ip), word(knobs, ik), dat) \
       using 1:2 title sprintf("%s  (phi:rate %s)", word(knobs, ik), word(points, ip)) \
       lw 2 lc ik pt (4 + 2 * ip) ps 1.3, \
       0.02 title "2 % target" dt 2 lc rgb "black" lw 1
}
