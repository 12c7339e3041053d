#!/usr/bin/env bash
# Runs one of this folder's LIGGGHTS 3.8 inputs (the Debian package liggghts) and prints its speed in
# particle-steps per second, the figure that bench/vs-liggghts and bench/vs-liggghts-3d set beside hotbed's.
#
# usage: bench/liggghts/run.sh BED [NP] [NTIME] [YWALLS]
#   BED     bed2d   the paper's 14,000-particle PP bed, one diameter deep (bed2d.in)
#           slab3d  42,000 particles of the same material in a slab five diameters deep (slab3d.in)
#   NP      MPI ranks of the timed run (2: the project's two cores)
#   NTIME   timed steps on the settled bed (bed2d: 20000, slab3d: 10000)
#   YWALLS  bed2d only: 1 adds the frictionless front and back walls, which no particle reaches (0)
#
# The settled bed is made once, with a fixed seed, and kept in $LIGGGHTS_WORK (default
# /tmp/hotbed-liggghts-BED) for the next run: bed2d settles 60,000 steps (0.78 s) on one rank, slab3d 40,000
# steps (0.52 s, as cases/pp_slab_settle.toml) on two. Delete that folder to settle again. LIGGGHTS_NSETTLE
# overrides the settling steps (a quick check that the inputs run; not for the benchmark's figure).
# Only the timed run's loop counts, as LIGGGHTS reports it ("Loop time of ..."): reading the restart and the
# analysis after the run are outside it. The last line is
#   liggghts_particle_steps_per_s=<particles x steps / loop time> np=<NP>
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bed=${1:?usage: run.sh bed2d|slab3d [NP] [NTIME] [YWALLS]}
np=${2:-2}
case "$bed" in
    bed2d)  ntime=${3:-20000}; ywalls=${4:-0}; nsettle=${LIGGGHTS_NSETTLE:-60000}; settle_ranks=1 ;;
    slab3d) ntime=${3:-10000}; ywalls=; nsettle=${LIGGGHTS_NSETTLE:-40000}; settle_ranks=2 ;;
    *) echo "run.sh: unknown bed '$bed' (bed2d or slab3d)" >&2; exit 2 ;;
esac
input="$here/$bed.in"

if ! command -v liggghts >/dev/null; then
    echo "installing LIGGGHTS (Debian packages liggghts, openmpi-bin) ..."
    apt-get install -y -qq liggghts openmpi-bin >/dev/null ||
        { apt-get update -qq >/dev/null && apt-get install -y -qq liggghts openmpi-bin >/dev/null; }
fi
# Open MPI refuses to start as root without these (the project's machines run as root).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

work=${LIGGGHTS_WORK:-/tmp/hotbed-liggghts-$bed}
mkdir -p "$work"
cd "$work"
if [ ! -f bed_settled.restart ]; then
    echo "settling the $bed bed once ($nsettle steps on $settle_ranks rank(s), minutes) in $work ..."
    mpirun -np "$settle_ranks" liggghts -in "$input" -var mode settle -var nsettle "$nsettle" \
        -log settle.log > settle.out
fi

tag=np${np}${ywalls:+_yw$ywalls}
extra=()
[ -n "$ywalls" ] && extra=(-var ywalls "$ywalls")
mpirun -np "$np" liggghts -in "$input" -var mode time -var ntime "$ntime" "${extra[@]}" \
    -var dumpfile "bed_final_$tag.dump" -log "time_$tag.log" > "time_$tag.out"

# "Loop time of T on P procs for N steps with M atoms"
read -r wall ranks steps atoms < <(awk -v n="$ntime" \
    '/^Loop time of/ && $9 == n {print $4, $6, $9, $12; exit}' "time_$tag.log")
[ -n "${atoms:-}" ] || { echo "run.sh: no loop time of $ntime steps in $work/time_$tag.log" >&2; exit 1; }
if [ "$bed" = bed2d ]; then
    python3 "$here/bed_height.py" "bed_final_$tag.dump" 0.154 0.001
else
    python3 "$here/bed_height.py" "bed_final_$tag.dump" 0.154 0.005
fi
echo "wall_s=$wall steps=$steps atoms=$atoms"
python3 -c "print('liggghts_particle_steps_per_s=%.6g np=%d' % ($atoms * $steps / $wall, $ranks))"
