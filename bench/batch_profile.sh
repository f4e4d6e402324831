#!/bin/sh
# Instructions per material point of update_batch and of the scalar loop over the same points
# (callgrind, one loop of 1024 points each): bench/batch_profile.sh <batch_profile binary>
bin=${1:?usage: batch_profile.sh <batch_profile binary>}
exec "$(dirname "$0")/points_profile.sh" "$bin" scalar_float batch_float scalar_double batch_double \
  scalar_tangent_float batch_tangent_float scalar_tangent_double batch_tangent_double
