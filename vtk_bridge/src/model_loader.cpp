#include "bsr_vtk/model_loader.hpp"

#include <vtkXMLPolyDataReader.h>

#include "bsr/error.hpp"
#include "bsr_io/file_gate.hpp"
#include "bsr_io/vtk_messages.hpp"

namespace bsr::vtk {

vtkSmartPointer<vtkPolyData> load_model(const std::string& path) {
  // Through the gate: a regular file, and VTK reads exactly the file checked.
  const io::File file = io::File::open(path, "model");
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(file.proc_path().c_str());
  io::VtkErrorTrap trap;
  trap.watch(reader);
  reader->Update();
  if (trap.caught()) throw Error(path + ": VTK: " + trap.line());
  vtkPolyData* out = reader->GetOutput();
  if (!out || out->GetNumberOfPolys() == 0) throw Error(path + ": the model has no polygons");
  return out;
}

}  // namespace bsr::vtk
