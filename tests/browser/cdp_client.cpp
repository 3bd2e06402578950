// The DevTools Protocol over --remote-debugging-pipe: fork/exec of Chromium with two pipes on its
// fds 3 and 4, NUL-separated JSON messages, poll() for the responses (cdp_client.h).

#include "cdp_client.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace voxnav::test {
namespace {

using Clock = std::chrono::steady_clock;

/// The children of this process whose command line mentions `text`, and its Chromium children that
/// are zombies already (a zombie has no command line left; its name is still "chrom...").
std::vector<pid_t> orphansOf(const std::string& text) {
  std::vector<pid_t> found;
  const std::string self = std::to_string(::getpid());
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    // pid (comm) state ppid ...: comm may hold spaces and parentheses, so read after the last ')'.
    const std::size_t close = line.rfind(')');
    if (close == std::string::npos) continue;
    const std::size_t open = line.find('(');
    const std::string comm = open == std::string::npos ? "" : line.substr(open + 1, close - open - 1);
    std::istringstream rest(line.substr(close + 1));
    std::string state, ppid;
    rest >> state >> ppid;
    if (ppid != self) continue;
    std::ifstream cmd(entry.path() / "cmdline", std::ios::binary);
    const std::string cmdline((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
    if (cmdline.find(text) != std::string::npos || (state == "Z" && comm.rfind("chrom", 0) == 0)) {
      found.push_back(static_cast<pid_t>(std::stol(name)));
    }
  }
  return found;
}

bool isExecutableFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

/// The text of one argument of a console call (a RemoteObject).
std::string remoteObjectText(const nlohmann::json& arg) {
  if (arg.contains("value")) return arg["value"].is_string() ? arg["value"].get<std::string>() : arg["value"].dump();
  if (arg.contains("description")) return arg["description"].get<std::string>();
  if (arg.contains("unserializableValue")) return arg["unserializableValue"].get<std::string>();
  return arg.value("type", std::string("?"));
}

/// " (url:line)" of a stack trace's top frame, "" when there is none.
std::string whereFrom(const nlohmann::json& stackTrace) {
  if (!stackTrace.is_object() || !stackTrace.contains("callFrames") || stackTrace["callFrames"].empty()) return "";
  const auto& f = stackTrace["callFrames"][0];
  return " (" + f.value("url", std::string()) + ":" + std::to_string(f.value("lineNumber", 0) + 1) + ")";
}

}  // namespace

std::string findChromium() {
  if (const char* env = std::getenv("CHROMIUM"); env != nullptr && *env != '\0') return env;
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  for (const char* name : {"chromium", "chromium-browser"}) {
    std::istringstream dirs(path);
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
      if (dir.empty()) continue;
      const std::string candidate = dir + "/" + name;
      if (isExecutableFile(candidate)) return candidate;
    }
  }
  return "";
}

std::string decodeBase64(const std::string& text) {
  std::string out;
  out.reserve(text.size() / 4 * 3);
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else if (c == '=') break;
    else if (c == '\n' || c == '\r' || c == ' ') continue;
    else throw CdpError(std::string("decodeBase64: not a base64 character: '") + c + "'");
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

Chromium::Chromium(const std::string& binary, const std::string& workDir, int width, int height)
    : workDir_(workDir), logPath_(workDir + "/chromium.log") {
  // A write to the pipe of a Chromium that died must fail with EPIPE, not kill the test.
  std::signal(SIGPIPE, SIG_IGN);
  // Chromium's helper processes become this process's children when the browser dies, not init's,
  // so that stop() can reap them and know that none is left.
  ::prctl(PR_SET_CHILD_SUBREAPER, 1);
  // Everything the child needs is built before fork(): after it, only async-signal-safe calls.
  const std::vector<std::string> args = {binary,
                                         "--headless=new",
                                         "--no-sandbox",
                                         "--use-angle=swiftshader",
                                         "--enable-unsafe-swiftshader",
                                         "--disable-gpu-sandbox",
                                         "--no-first-run",
                                         "--no-default-browser-check",
                                         "--disable-extensions",
                                         "--disable-background-networking",
                                         "--disable-component-update",
                                         "--disable-sync",
                                         "--mute-audio",
                                         "--hide-scrollbars",
                                         "--user-data-dir=" + workDir + "/profile",
                                         "--window-size=" + std::to_string(width) + "," + std::to_string(height),
                                         "--remote-debugging-pipe",
                                         "about:blank"};
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // Chromium's crash handler keeps its database under $XDG_CONFIG_HOME/chromium whatever the
  // profile: there it lands in workDir, and its command line names workDir (see stop()).
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "XDG_CONFIG_HOME=", 16) != 0 && std::strncmp(*e, "XDG_CACHE_HOME=", 15) != 0) env.emplace_back(*e);
  }
  env.push_back("XDG_CONFIG_HOME=" + workDir + "/xdg-config");
  env.push_back("XDG_CACHE_HOME=" + workDir + "/xdg-cache");
  std::vector<char*> envp;
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  int toChild[2], fromChild[2];
  if (::pipe2(toChild, O_CLOEXEC) != 0) throw CdpError(std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(fromChild, O_CLOEXEC) != 0) {
    ::close(toChild[0]);
    ::close(toChild[1]);
    throw CdpError(std::string("pipe: ") + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    for (int fd : {toChild[0], toChild[1], fromChild[0], fromChild[1]}) ::close(fd);
    throw CdpError(std::string("fork: ") + std::strerror(errno));
  }
  if (pid_ == 0) {
    // The child: its own process group (killed as a whole), dead with the test, fds 3 and 4 the pipes.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);
    // Above 4 first, so that dup2 onto 3 and 4 cannot clobber a pipe end that happens to be 3 or 4.
    const int in = ::fcntl(toChild[0], F_DUPFD_CLOEXEC, 10);
    const int out = ::fcntl(fromChild[1], F_DUPFD_CLOEXEC, 10);
    const int logFd = ::open(logPath_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int nullFd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (in < 0 || out < 0 || logFd < 0 || nullFd < 0) ::_exit(125);
    if (::dup2(nullFd, 0) < 0 || ::dup2(logFd, 1) < 0 || ::dup2(logFd, 2) < 0 || ::dup2(in, 3) < 0 || ::dup2(out, 4) < 0) {
      ::_exit(125);
    }
    ::execve(argv[0], argv.data(), envp.data());
    const char msg[] = "cdp_client: execv of Chromium failed\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::setpgid(pid_, pid_);  // also from the parent, so the group exists before stop() may signal it
  ::close(toChild[0]);
  ::close(fromChild[1]);
  toChrome_ = toChild[1];
  fromChrome_ = fromChild[0];
  ::fcntl(fromChrome_, F_SETFL, ::fcntl(fromChrome_, F_GETFL) | O_NONBLOCK);
  try {
    const nlohmann::json v = call("Browser.getVersion", nlohmann::json::object(), "", 30.0);
    version_ = v.value("product", std::string());
  } catch (const CdpError& e) {
    std::string message = std::string(e.what()) + "\n--- " + logPath_ + " ---\n" + log();
    stop();
    throw CdpError(message);
  }
}

Chromium::~Chromium() { stop(); }

void Chromium::stop() {
  if (toChrome_ >= 0) ::close(toChrome_);
  if (fromChrome_ >= 0) ::close(fromChrome_);
  toChrome_ = fromChrome_ = -1;
  if (pid_ <= 0) return;
  // Closing its pipe makes Chromium quit; SIGTERM to the group, then SIGKILL after 3 s at the latest.
  ::kill(-pid_, SIGTERM);
  int status = 0;
  bool exited = false;
  const auto deadline = Clock::now() + std::chrono::seconds(3);
  while (Clock::now() < deadline) {
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_ || (r < 0 && errno == ECHILD)) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // The renderer, GPU and utility processes share the group: none may outlive the browser. They
  // were reparented to this process (a child subreaper, see the constructor) when the browser
  // died, so they are reaped here too: when stop() returns, the group is gone.
  ::kill(-pid_, SIGKILL);
  if (!exited) ::waitpid(pid_, &status, 0);
  const auto reapDeadline = Clock::now() + std::chrono::seconds(5);
  while (Clock::now() < reapDeadline) {
    const pid_t r = ::waitpid(-pid_, &status, WNOHANG);
    if (r < 0) break;  // ECHILD: no process of the group is left
    if (r == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // chrome_crashpad_handler runs in a session of its own, out of the group's reach; orphaned, it
  // became a child of this process. It is found by its command line, which names workDir.
  for (const pid_t p : orphansOf(workDir_)) {
    ::kill(p, SIGKILL);
    ::waitpid(p, &status, 0);
  }
  pid_ = -1;
}

void Chromium::fail(const std::string& what) {
  throw CdpError(what + " (Chromium's log: " + logPath_ + ")");
}

void Chromium::send(const nlohmann::json& message) {
  const std::string text = message.dump() + '\0';
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(toChrome_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("cannot send " + message.value("method", std::string()) + " to Chromium: " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

bool Chromium::readSome(int timeoutMs) {
  pollfd p{fromChrome_, POLLIN, 0};
  const int r = ::poll(&p, 1, std::max(timeoutMs, 0));
  if (r < 0 && errno == EINTR) return true;
  if (r < 0) fail(std::string("poll: ") + std::strerror(errno));
  if (r == 0) return true;
  bool open = true;
  char chunk[65536];
  for (;;) {
    const ssize_t n = ::read(fromChrome_, chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) open = false;
    else if (errno == EINTR) continue;
    else if (errno != EAGAIN && errno != EWOULDBLOCK) open = false;
    break;
  }
  std::size_t start = 0;
  for (std::size_t nul; (nul = buffer_.find('\0', start)) != std::string::npos; start = nul + 1) {
    handle(buffer_.substr(start, nul - start));
  }
  buffer_.erase(0, start);
  return open;
}

void Chromium::handle(const std::string& text) {
  nlohmann::json message;
  try {
    message = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("Chromium sent a message that is not JSON: ") + e.what());
  }
  if (message.contains("id")) {
    responses_.push_back(std::move(message));
  } else if (message.contains("method")) {
    noteEvent(message);
    events_.push_back(std::move(message));
  }
}

void Chromium::noteEvent(const nlohmann::json& event) {
  const std::string method = event["method"];
  const nlohmann::json params = event.value("params", nlohmann::json::object());
  if (method == "Runtime.consoleAPICalled") {
    const std::string type = params.value("type", std::string());
    if (type != "error" && type != "assert") return;
    std::string text;
    for (const auto& arg : params.value("args", nlohmann::json::array())) {
      text += (text.empty() ? "" : " ") + remoteObjectText(arg);
    }
    errors_.push_back({"console." + type, text + whereFrom(params.value("stackTrace", nlohmann::json()))});
  } else if (method == "Runtime.exceptionThrown") {
    const nlohmann::json d = params.value("exceptionDetails", nlohmann::json::object());
    std::string text = d.value("text", std::string());
    if (d.contains("exception") && d["exception"].contains("description")) {
      text += " " + d["exception"]["description"].get<std::string>();
    }
    text += " (" + d.value("url", std::string()) + ":" + std::to_string(d.value("lineNumber", 0) + 1) + ")";
    errors_.push_back({"exception", text});
  } else if (method == "Log.entryAdded") {
    const nlohmann::json e = params.value("entry", nlohmann::json::object());
    if (e.value("level", std::string()) != "error") return;
    std::string text = e.value("text", std::string());
    if (e.contains("url")) text += " (" + e["url"].get<std::string>() + ")";
    errors_.push_back({"log:" + e.value("source", std::string("?")), text});
  } else if (method == "Inspector.targetCrashed") {
    errors_.push_back({"crash", "the page's renderer crashed"});
  }
}

nlohmann::json Chromium::call(const std::string& method, const nlohmann::json& params, const std::string& sessionId,
                             double timeoutSeconds) {
  if (pid_ <= 0 || toChrome_ < 0) fail(method + ": Chromium is not running");
  const std::int64_t id = nextId_++;
  nlohmann::json message = {{"id", id}, {"method", method}, {"params", params}};
  if (!sessionId.empty()) message["sessionId"] = sessionId;
  send(message);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutSeconds));
  for (;;) {
    const auto it = std::find_if(responses_.begin(), responses_.end(), [&](const nlohmann::json& r) { return r["id"] == id; });
    if (it != responses_.end()) {
      const nlohmann::json response = std::move(*it);
      responses_.erase(it);
      if (response.contains("error")) {
        const auto& e = response["error"];
        fail(method + " failed: " + e.value("message", std::string("?")) +
             (e.contains("data") ? " (" + e["data"].dump() + ")" : std::string()));
      }
      return response.value("result", nlohmann::json::object());
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) fail(method + ": no answer from Chromium within " + std::to_string(timeoutSeconds) + " s");
    if (!readSome(static_cast<int>(std::min<long long>(left, 200)))) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      std::string how = "closed the pipe";
      if (r == pid_) {
        how = WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                : "was killed by signal " + std::to_string(WTERMSIG(status));
        pid_ = -1;
      }
      fail(method + ": Chromium " + how + " before answering");
    }
  }
}

void Chromium::drainEvents(double timeoutSeconds) {
  if (fromChrome_ < 0) return;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutSeconds));
  do {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (!readSome(static_cast<int>(std::max<long long>(left, 0)))) return;
  } while (Clock::now() < deadline);
}

std::string Chromium::openPage() {
  const nlohmann::json target = call("Target.createTarget", {{"url", "about:blank"}});
  const nlohmann::json attached = call("Target.attachToTarget", {{"targetId", target.at("targetId")}, {"flatten", true}});
  const std::string session = attached.at("sessionId");
  for (const char* domain : {"Runtime.enable", "Log.enable", "Page.enable"}) call(domain, nlohmann::json::object(), session);
  return session;
}

std::string Chromium::consoleErrorText() const {
  std::string text;
  for (const auto& e : errors_) text += e.kind + ": " + e.text + "\n";
  return text;
}

std::string Chromium::log(std::size_t maxBytes) const {
  std::ifstream in(logPath_);
  std::string text, line;
  while (std::getline(in, line)) {
    const bool noise = line.find(":ERROR:dbus/") != std::string::npos || line.find("unexpected operator") != std::string::npos;
    if (!noise) text += line + "\n";
  }
  return text.size() > maxBytes ? "..." + text.substr(text.size() - maxBytes) : text;
}

void Page::setViewport(int width, int height) {
  call("Emulation.setDeviceMetricsOverride", {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}});
}

void Page::navigate(const std::string& url) {
  const nlohmann::json r = call("Page.navigate", {{"url", url}}, 30.0);
  if (r.contains("errorText") && !r["errorText"].get<std::string>().empty()) {
    throw CdpError("cannot open " + url + ": " + r["errorText"].get<std::string>());
  }
}

double Page::waitForWebGl() {
  const nlohmann::json ms = evaluate(
      "(() => { const t = performance.now(); const gl = document.createElement('canvas').getContext('webgl');"
      " const ms = performance.now() - t; if (gl) { const e = gl.getExtension('WEBGL_lose_context'); if (e) e.loseContext(); }"
      " return gl ? ms : -1; })()",
      false, 60.0);
  if (!ms.is_number() || ms.get<double>() < 0.0) throw CdpError("Chromium gives no WebGL context (" + ms.dump() + ")");
  return ms.get<double>();
}

void Page::waitForViewer(double timeoutSeconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutSeconds);
  std::string state;
  for (;;) {
    state = evaluate("(() => { const v = window.voxnav; return v ? String(v.state) : 'no window.voxnav'; })()");
    if (state == "ready" || state == "error") break;
    if (!browser_.consoleErrors().empty()) break;
    if (std::chrono::steady_clock::now() > deadline) {
      throw CdpError("the page is not ready after " + std::to_string(timeoutSeconds) + " s (window.voxnav.state: " + state + ")\n" +
                     browser_.consoleErrorText());
    }
    browser_.drainEvents(0.1);
  }
  browser_.drainEvents(0.05);
  if (state != "ready" || !browser_.consoleErrors().empty()) {
    // window.voxnav.error: the page's own message, where it gives one.
    const std::string error = evaluate("String((window.voxnav && window.voxnav.error) || '')");
    throw CdpError("the page reported errors while loading (window.voxnav.state: " + state +
                   (error.empty() ? "" : ", window.voxnav.error: " + error) + "):\n" + browser_.consoleErrorText());
  }
}

nlohmann::json Page::evaluate(const std::string& expression, bool awaitPromise, double timeoutSeconds) {
  const nlohmann::json params = {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", awaitPromise}};
  const nlohmann::json r = call("Runtime.evaluate", params, timeoutSeconds);
  if (r.contains("exceptionDetails")) {
    const auto& d = r["exceptionDetails"];
    std::string text = d.value("text", std::string());
    if (d.contains("exception") && d["exception"].contains("description")) {
      text += " " + d["exception"]["description"].get<std::string>();
    }
    throw CdpError("the page threw evaluating `" + expression + "`: " + text);
  }
  const nlohmann::json result = r.value("result", nlohmann::json::object());
  return result.contains("value") ? result["value"] : nlohmann::json();
}

std::string Page::screenshotPng() {
  const nlohmann::json r = call("Page.captureScreenshot", {{"format", "png"}}, 30.0);
  return decodeBase64(r.at("data").get<std::string>());
}

void Page::click(double x, double y) {
  call("Input.dispatchMouseEvent", {{"type", "mouseMoved"}, {"x", x}, {"y", y}});
  for (const auto& [type, buttons] : {std::pair{"mousePressed", 1}, std::pair{"mouseReleased", 0}}) {
    call("Input.dispatchMouseEvent",
         {{"type", type}, {"x", x}, {"y", y}, {"button", "left"}, {"buttons", buttons}, {"clickCount", 1}});
  }
}

}  // namespace voxnav::test
