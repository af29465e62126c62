// The X server resets when its last client disconnects, and a window opened in that moment
// made VTK abort the process ("bad X server connection"): the bench died that way after
// minutes of views made and dropped in turn. tests/CMakeLists.txt also runs this under an X
// server of its own, where no other test's connection keeps the server from resetting.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "bsr/error.hpp"
#include "bsr_vtk/frame_image.hpp"
#include "bsr_vtk/offscreen_window.hpp"

namespace {

TEST(OffscreenWindow, WindowsMadeAndDroppedInTurnOutliveTheServerReset) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "needs an X display (xvfb-run)";
  // Without the held connection this aborted in each of 3 runs under a server of its own,
  // 0.6 to 3.3 s in (of about 11 s for all the windows).
  constexpr int kWindows = 120;
  for (int i = 0; i < kWindows; ++i) {
    auto window = bsr::vtk::new_offscreen_window("OffscreenWindow test");
    window->SetSize(16, 16);
    auto renderer = vtkSmartPointer<vtkRenderer>::New();
    renderer->SetBackground(0.0, 1.0, 0.0);
    window->AddRenderer(renderer);
    window->Render();
    const bsr::Frame f = bsr::vtk::read_window(window);
    ASSERT_EQ(f.width, 16);
    ASSERT_EQ(f.rgba[1], 255) << "window " << i << " rendered nothing";
    window->Finalize();
  }
}

// Restores DISPLAY however the test leaves.
class DisplayVariable {
 public:
  explicit DisplayVariable(const char* value) {
    const char* old = std::getenv("DISPLAY");
    if (old) saved_ = old;
    setenv("DISPLAY", value, 1);
  }
  ~DisplayVariable() {
    if (saved_) {
      setenv("DISPLAY", saved_->c_str(), 1);
    } else {
      unsetenv("DISPLAY");
    }
  }
  DisplayVariable(const DisplayVariable&) = delete;
  DisplayVariable& operator=(const DisplayVariable&) = delete;

 private:
  std::optional<std::string> saved_;
};

TEST(OffscreenWindow, NoDisplayIsAnErrorNamingWhatNeedsIt) {
  // CTest runs each test in a process of its own, so no display is held yet.
  const DisplayVariable no_server(":31999");
  try {
    bsr::vtk::hold_display("the test's view");
    GTEST_SKIP() << "a display was already held by this process, or :31999 exists";
  } catch (const bsr::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the test's view needs an X display"), std::string::npos) << what;
    EXPECT_NE(what.find("DISPLAY=:31999 cannot be opened"), std::string::npos) << what;
  }
}

}  // namespace
