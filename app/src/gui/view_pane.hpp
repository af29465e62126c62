#pragma once
// One view's pane: its caption over its VTK render window (a QVTKOpenGLNativeWidget).
#include <QWidget>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkSmartPointer.h>

class QLabel;
class QVTKOpenGLNativeWidget;

namespace bsr::gui {

class ViewPane : public QWidget {
  Q_OBJECT

 public:
  explicit ViewPane(const QString& name, QWidget* parent = nullptr);
  ~ViewPane() override;

  // The pane's render window, with the widget's interactor.
  vtkGenericOpenGLRenderWindow* window() const { return window_; }
  void set_caption(const QString& text);
  QString caption() const;

 private:
  QLabel* caption_ = nullptr;
  QVTKOpenGLNativeWidget* widget_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
};

}  // namespace bsr::gui
