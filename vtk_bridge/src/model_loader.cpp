#include "bsr_vtk/model_loader.hpp"

#include <vtkXMLPolyDataReader.h>

#include <filesystem>

#include "bsr/error.hpp"
#include "bsr_io/vtk_messages.hpp"

namespace bsr::vtk {

vtkSmartPointer<vtkPolyData> load_model(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such model file");
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(path.c_str());
  io::VtkErrorTrap trap;
  trap.watch(reader);
  reader->Update();
  if (trap.caught()) throw Error(path + ": VTK: " + trap.line());
  vtkPolyData* out = reader->GetOutput();
  if (!out || out->GetNumberOfPolys() == 0) throw Error(path + ": the model has no polygons");
  return out;
}

}  // namespace bsr::vtk
