#pragma once
// A Qt6 widget that shows a VTK renderer.
//
// Why by hand: Debian 12's VTK ships its Qt integration (QVTKOpenGLNativeWidget) built against
// Qt5, and Qt5 and Qt6 cannot share a process. This is the same pattern VTK's own widget uses:
// a QOpenGLWidget drives a vtkGenericOpenGLRenderWindow in Qt's GL context, VTK renders into
// its own framebuffer and the result is blitted into the widget's framebuffer in paintGL().
// Mouse and wheel events are forwarded to a vtkGenericRenderWindowInteractor with a trackball
// camera style (left: orbit, middle or shift+left: pan, wheel or right: zoom).
#include <QOpenGLWidget>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;
class vtkObject;

namespace lchf::widgets {

class VtkView : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkView(QWidget* parent = nullptr);
  ~VtkView() override;

  vtkRenderer* renderer() const;
  vtkGenericOpenGLRenderWindow* renderWindow() const;
  vtkGenericRenderWindowInteractor* interactor() const;
  // VTK display coordinates (pixels, origin bottom left) of a widget position, and back.
  QPointF toDisplay(QPointF widget_pos) const;
  QPointF fromDisplay(QPointF display_pos) const;
  // Widget position where a world point (the renderer's coordinates) is drawn.
  QPointF widgetPosOfWorld(double x, double y, double z) const;
  // Schedules a repaint that re-renders the VTK scene.
  void requestRender();

  // Call before the QApplication exists: VTK needs a 3.2 core profile.
  static void setDefaultSurfaceFormat();

 signals:
  // A press and release of one button without moving between them (a pick, not a drag).
  void clicked(QPointF widget_pos, Qt::MouseButton button, Qt::KeyboardModifiers modifiers);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  void onRenderWindowEvent(vtkObject* caller, unsigned long event_id, void* call_data);
  void setEventInformation(const QPointF& pos, Qt::KeyboardModifiers modifiers);

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> render_window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkRenderer> renderer_;
  bool in_paint_ = false;
  QPointF press_pos_;
  bool gl_ready_ = false;
};

}  // namespace lchf::widgets
