skidvio_module(NAME core DEPS Eigen3::Eigen yaml-cpp ${OpenCV_LIBS})
# Eigen takes the work blocks of its large products and triangular solves
# (the MSCKF update's, up to about 250 x 250 of the window's state) from the
# stack up to this many bytes, and from the heap beyond: 128 kB by default,
# which the default window's blocks exceed (153 x 120 doubles, 147 kB), so
# each such update allocated (issue 21: no allocation per keyframe). 512 kB covers windows up
# to about 250 state dimensions at up to 1 MB of stack (docs/library.md
# "Memory"). PUBLIC: every target that includes Eigen through core builds
# with the same limit.
target_compile_definitions(skidvio_core PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=524288)
