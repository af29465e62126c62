#pragma once
// The VTK views' methods as a test parameter: every method, named as gtest allows.
#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "bsr_vtk/vtk_view.hpp"

namespace bsr::vtk {
// GoogleTest prints the parameter after each case's CTest name: the method's name, not its
// bytes. Found by argument-dependent lookup, so it lives with VtkMethod.
inline void PrintTo(VtkMethod m, std::ostream* os) { *os << to_string(m); }
}  // namespace bsr::vtk

namespace bsr::test {

inline auto every_vtk_method() {
  return ::testing::Values(vtk::VtkMethod::RaycastCpu, vtk::VtkMethod::RaycastGpu,
                           vtk::VtkMethod::Surface);
}

inline std::string vtk_method_name(const ::testing::TestParamInfo<vtk::VtkMethod>& info) {
  std::string n = vtk::to_string(info.param);
  for (char& ch : n) ch = ch == '-' ? '_' : ch;
  return n;
}

}  // namespace bsr::test
