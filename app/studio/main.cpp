// lchf-studio: the desktop application. Thin on purpose: everything lives in widgets/ and core/.
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>

#include "main_window.h"
#include "vtk_view.h"

int main(int argc, char** argv) {
  lchf::widgets::VtkView::setDefaultSurfaceFormat();  // before the QApplication exists
  QApplication app(argc, argv);
  QApplication::setOrganizationName("LCHF Studio");
  QApplication::setApplicationName("lchf-studio");
  QCommandLineParser parser;
  parser.setApplicationDescription("LCHF Studio: 6-DoF object detection and dataset annotation");
  parser.addHelpOption();
  parser.addPositionalArgument("dataset", "BOP dataset folder to open");
  QCommandLineOption frame_option("frame", "Frame index to show first", "index", "0");
  QCommandLineOption screenshot_option("screenshot", "Save a screenshot of the window to FILE and quit", "file");
  parser.addOption(frame_option);
  parser.addOption(screenshot_option);
  parser.process(app);

  lchf::widgets::MainWindow window;
  window.show();
  if (!parser.positionalArguments().isEmpty()) {
    if (window.openDataset(parser.positionalArguments().first())) {
      window.showFrameIndex(parser.value(frame_option).toInt());
    }
  }
  if (parser.isSet(screenshot_option)) {
    const QString file = parser.value(screenshot_option);
    // Let the views lay out and the 3D view render before grabbing.
    QTimer::singleShot(1500, &window, [&window, file] {
      const bool ok = window.grab().save(file);
      QApplication::exit(ok ? 0 : 1);
    });
  }
  return app.exec();
}
