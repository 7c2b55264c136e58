#pragma once
/// First include of every BA test file: Ceres brings glog, whose CHECK macro
/// would replace Catch's (an abort instead of a reported failure). glog's
/// headers go first, its CHECK is dropped, and Catch's is defined after.
#include <ceres/ceres.h>
#undef CHECK
#include <catch2/catch.hpp>
