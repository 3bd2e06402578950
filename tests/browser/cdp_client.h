#pragma once
/// \file cdp_client.h
/// \brief A headless Chromium driven by the Chrome DevTools Protocol over a pipe, for the tests of
///        the pages voxnav writes (tests/browser).
///
/// Chromium is started with `--remote-debugging-pipe`: it reads commands from its fd 3 and writes
/// responses and events to its fd 4, each message a JSON text followed by a NUL byte. Commands
/// carry increasing ids; call() waits (poll()) for the response with the same id and keeps the
/// events that arrive in between. Page commands go to a page target attached with
/// `Target.attachToTarget {flatten: true}`, i.e. they carry that target's `sessionId`.
///
/// Chromium runs in its own process group with its stdout and stderr in `<workDir>/chromium.log`,
/// its profile in `<workDir>/profile` and its XDG config and cache (where the crash handler keeps
/// its database) in `<workDir>/xdg-*`. The destructor kills the whole group and the crash handler
/// (a session of its own) and reaps them all (the test process is made a child subreaper), so no
/// Chromium process outlives its Chromium object, whatever the test did.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <sys/types.h>

#include <nlohmann/json.hpp>

namespace voxnav::test {

/// A failure to talk to Chromium: it did not start, died, timed out, or answered a command with an
/// error. The message names the command.
class CdpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The Chromium to use: $CHROMIUM when set (even when it is not executable: the start then fails
/// and says so), else `chromium` or `chromium-browser` found in $PATH; "" when there is none.
[[nodiscard]] std::string findChromium();

/// Standard base64 (RFC 4648, with padding; whitespace skipped) to bytes. Throws CdpError on
/// another character.
[[nodiscard]] std::string decodeBase64(const std::string& text);

/// Something the page reported as an error: a console.error / console.assert call
/// (Runtime.consoleAPICalled), an uncaught exception or rejection (Runtime.exceptionThrown), or a
/// log entry of level error (Log.entryAdded, e.g. a script or resource that failed to load).
struct ConsoleError {
  std::string kind;  ///< "console.error", "console.assert", "exception" or "log:<source>"
  std::string text;  ///< the message (and, where known, the URL and line)
};

class Chromium {
 public:
  /// Starts `binary` headless (SwiftShader WebGL, no sandbox: the tests run as root) with a window
  /// of width x height pixels, a fresh profile and its log in `workDir` (which must exist). Throws
  /// CdpError when it cannot be started or does not answer `Browser.getVersion` within 30 s.
  Chromium(const std::string& binary, const std::string& workDir, int width, int height);
  ~Chromium();
  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;

  /// Sends `method` with `params` (to the page session `sessionId`, or the browser when empty) and
  /// returns the response's `result`. Throws CdpError naming the method on an error response, when
  /// no response came within `timeoutSeconds`, or when Chromium exited.
  nlohmann::json call(const std::string& method, const nlohmann::json& params = nlohmann::json::object(),
                      const std::string& sessionId = "", double timeoutSeconds = 15.0);

  /// Opens a blank page target, attaches to it (flatten) and enables Runtime, Log and Page on it;
  /// returns its session id.
  std::string openPage();

  /// The browser's version string (`Browser.getVersion`'s product), read at start.
  [[nodiscard]] const std::string& version() const { return version_; }
  /// Every event received so far, in order (each the whole message: method, params, sessionId).
  [[nodiscard]] const std::vector<nlohmann::json>& events() const { return events_; }
  /// The errors the pages reported so far (see ConsoleError), in order.
  [[nodiscard]] const std::vector<ConsoleError>& consoleErrors() const { return errors_; }
  /// The errors as text, one a line ("" when none), for test messages.
  [[nodiscard]] std::string consoleErrorText() const;
  /// Chromium's stdout and stderr so far (the last `maxBytes` of them), without the noise of a
  /// machine without D-Bus (`ERROR:dbus/...` lines) and of the Debian launcher's shm test.
  [[nodiscard]] std::string log(std::size_t maxBytes = 8000) const;
  [[nodiscard]] const std::string& logPath() const { return logPath_; }
  [[nodiscard]] pid_t pid() const { return pid_; }

  /// Reads and keeps the events that are already waiting (without blocking longer than
  /// `timeoutSeconds`); useful before checking consoleErrors().
  void drainEvents(double timeoutSeconds = 0.0);

 private:
  void send(const nlohmann::json& message);
  /// Reads what is available within `timeoutMs` into the buffer and handles every complete
  /// message; false when the pipe closed.
  bool readSome(int timeoutMs);
  void handle(const std::string& text);
  void noteEvent(const nlohmann::json& event);
  [[noreturn]] void fail(const std::string& what);
  void stop();

  pid_t pid_ = -1;
  int toChrome_ = -1;    ///< our end of Chromium's fd 3
  int fromChrome_ = -1;  ///< our end of Chromium's fd 4
  std::int64_t nextId_ = 1;
  std::string buffer_;   ///< bytes read but not yet ending in a NUL
  std::vector<nlohmann::json> responses_;  ///< responses not yet claimed by call()
  std::vector<nlohmann::json> events_;
  std::vector<ConsoleError> errors_;
  std::string workDir_;
  std::string logPath_;
  std::string version_;
};

/// A page (one attached target) of a Chromium object: the commands the tests need.
class Page {
 public:
  Page(Chromium& browser, std::string sessionId) : browser_(browser), session_(std::move(sessionId)) {}

  nlohmann::json call(const std::string& method, const nlohmann::json& params = nlohmann::json::object(),
                      double timeoutSeconds = 15.0) {
    return browser_.call(method, params, session_, timeoutSeconds);
  }
  /// The viewport: width x height CSS pixels at device scale 1 (so screenshots have that size).
  void setViewport(int width, int height);
  /// Navigates to `url`; throws CdpError with Chromium's errorText when the navigation failed.
  void navigate(const std::string& url);
  /// Evaluates `expression` in the page (awaiting it when it is a Promise and `awaitPromise`) and
  /// returns its value (returnByValue). Throws CdpError with the exception's text when it threw or
  /// the Promise was rejected.
  nlohmann::json evaluate(const std::string& expression, bool awaitPromise = false, double timeoutSeconds = 15.0);
  /// The viewport as PNG bytes (Page.captureScreenshot).
  std::string screenshotPng();
  /// A left click at viewport pixel (x, y): mouseMoved, mousePressed, mouseReleased.
  void click(double x, double y);

  /// Makes (and loses again) a WebGL context on this page and returns the milliseconds that took;
  /// throws CdpError when the browser gives none. Chromium brings its GPU process up after its own
  /// start, and a context waits for it: called on the blank page, this leaves the browser in the
  /// state of one that is already running when a user opens a page.
  double waitForWebGl();

  /// Polls `window.voxnav.state` (a page of `voxnav view`) until it is 'ready', for at most
  /// `timeoutSeconds`. Throws CdpError on 'error' (with the page's own message), on any console
  /// error (ConsoleError) and on the timeout.
  void waitForViewer(double timeoutSeconds = 60.0);

 private:
  Chromium& browser_;
  std::string session_;
};

}  // namespace voxnav::test
