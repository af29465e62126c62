#include "bsr_vtk/model_loader.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>

#include "bsr/error.hpp"

namespace bsr::vtk {

vtkSmartPointer<vtkPolyData> load_model(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such model file");
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(path.c_str());
  std::string problem;
  auto observer = vtkSmartPointer<vtkCallbackCommand>::New();
  observer->SetClientData(&problem);
  observer->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
    auto* p = static_cast<std::string*>(client);
    if (p->empty()) p->assign(call ? static_cast<const char*>(call) : "VTK reported an error");
  });
  reader->AddObserver(vtkCommand::ErrorEvent, observer);
  reader->Update();
  if (!problem.empty()) {
    while (!problem.empty() && (problem.back() == '\n' || problem.back() == ' '))
      problem.pop_back();
    if (const auto p = problem.rfind('\n'); p != std::string::npos) problem = problem.substr(p + 1);
    throw Error(path + ": VTK: " + problem);
  }
  vtkPolyData* out = reader->GetOutput();
  if (!out || out->GetNumberOfPolys() == 0) throw Error(path + ": the model has no polygons");
  return out;
}

}  // namespace bsr::vtk
