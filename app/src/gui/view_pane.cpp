#include "view_pane.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <QLabel>
#include <QVBoxLayout>

#include <vtkGenericOpenGLRenderWindow.h>

namespace bsr::gui {

ViewPane::ViewPane(const QString& name, QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  caption_ = new QLabel(name);
  // Text that changes every frame must not resize the window (a resized view is a new view
  // for BSR): clipped where the pane is narrow, whole in the tooltip.
  caption_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  layout->addWidget(caption_);
  widget_ = new QVTKOpenGLNativeWidget;
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  widget_->setRenderWindow(window_);
  layout->addWidget(widget_, 1);
}

ViewPane::~ViewPane() = default;

void ViewPane::set_caption(const QString& text) {
  if (caption_->text() == text) return;
  caption_->setText(text);
  caption_->setToolTip(text);
}

QString ViewPane::caption() const { return caption_->text(); }

}  // namespace bsr::gui
