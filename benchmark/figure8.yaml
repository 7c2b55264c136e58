# A figure-8 of about 250 s for the CPU-per-second-of-data measurement of the
# low-cpu profile (issue 21; benchmark/profile_cpu.sh): four circles of 5 m
# radius at 0.5 m/s, alternating left and right, like the 253 s figure-8 of
# the issue's OpenVINS comparison (10 Hz images, ~2.4 keyframes a second).
# The `short` scenario underneath: its terrain, slip and landmark world.
scenario: short
max_duration_s: 0
start_still_s: 3
end_still_s: 3
script: "arc 5 360 0.5; arc 5 -360 0.5; arc 5 360 0.5; arc 5 -360 0.5"
