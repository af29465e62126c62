// The controller replaces the window only once a load succeeded: a bad file leaves the window
// as it was (with the reader's one line), a good one replaces it (the progress dialog of the
// load must not belong to the window it replaces); a scene with unsaved changes is replaced
// only once the user saved or discarded them.
#include <QtTest/QtTest>

#include <fstream>

#include "gui/controller.hpp"
#include "gui/main_window.hpp"

namespace bsr::gui {

class ControllerTest : public QObject {
  Q_OBJECT

 private slots:
  void failedLoadsKeepTheWindowGoodOnesReplaceIt() {
    Controller c(vtk::VtkMethod::RaycastCpu, false);
    app::SceneOptions small;
    small.phantom = true;
    small.phantom_dims = "60x72x66";
    small.spacing = "3,3,3";
    QCOMPARE(QString::fromStdString(c.open(small, std::nullopt)), QString());
    MainWindow* first = c.window();
    QVERIFY(first != nullptr);

    const QString bad = QDir::temp().filePath("bsr_controller_test_bad.nrrd");
    { std::ofstream(bad.toStdString()) << "not a nrrd"; }
    app::SceneOptions broken;
    broken.files = {bad.toStdString()};
    const QString error = QString::fromStdString(c.open(broken, std::nullopt));
    QVERIFY2(error.contains(bad), qPrintable(error));
    QVERIFY(c.window() == first);  // still there, still usable
    first->render_all();

    app::SceneOptions other = small;
    other.phantom_dims = "50x60x55";
    QCOMPARE(QString::fromStdString(c.open(other, std::nullopt)), QString());
    QVERIFY(c.window() != nullptr);
    QCOMPARE(c.window()->bsr_renderer().volume().dims[0], std::int64_t{50});
    c.window()->render_all();
    QFile::remove(bad);
  }

  void openingOverUnsavedChangesAsksFirst() {
    Controller c(vtk::VtkMethod::RaycastCpu, false);
    app::SceneOptions small;
    small.phantom = true;
    small.phantom_dims = "50x60x55";
    small.spacing = "3,3,3";
    QCOMPARE(QString::fromStdString(c.open(small, std::nullopt)), QString());
    MainWindow* first = c.window();
    int asked = 0;
    auto answer = MainWindow::UnsavedAnswer::Cancel;
    first->set_unsaved_prompt([&] {
      ++asked;
      return answer;
    });
    Substance s = first->model().substances()[1];
    s.opacity = 0.4f;
    first->set_substance(1, s);
    const QString error = QString::fromStdString(c.open(small, std::nullopt));
    QVERIFY2(error.contains("unsaved changes"), qPrintable(error));
    QCOMPARE(asked, 1);
    QVERIFY(c.window() == first);  // kept, with its edit
    QCOMPARE(c.window()->model().substances()[1].opacity, 0.4f);
    answer = MainWindow::UnsavedAnswer::Discard;
    QCOMPARE(QString::fromStdString(c.open(small, std::nullopt)), QString());
    QCOMPARE(asked, 2);
    QVERIFY(c.window() != nullptr);
    QVERIFY(c.window()->model().substances()[1].opacity != 0.4f);
  }
};

}  // namespace bsr::gui

QTEST_MAIN(bsr::gui::ControllerTest)
#include "controller_test.moc"
