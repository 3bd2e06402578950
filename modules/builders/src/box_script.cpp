/// \file box_script.cpp
/// \brief Box scripts: lexer, recursive-descent parser and tree-walking evaluator.
///
/// The script is tokenized (numbers carry their unit, newlines end statements except inside
/// parentheses), parsed into statements with source locations, then evaluated in order. `include`
/// parses the named file when it is reached, so parts and variables it defines become visible
/// from then on; an include stack rejects cycles. Evaluation produces a list of boxes in world
/// metres; rasterizeBoxes() then fills the grid row by row. Every error is reported as an
/// InputError with file, line and column, the way compilers report them.
///
/// Limits (BoxScriptLimits, box_script.h), so that no file can crash or hang it. Recursion
/// happens only where the script nests: a parenthesis (a group, a vector, a call) or a block opens
/// a level; parentheses are counted by the lexer and the parser, blocks by the parser (`Nesting`,
/// each kind on its own), and the evaluator counts loops, part uses and includes inside one another;
/// past maxDepth the InputError names the place. Everything flat
/// is iterative: a chain `a + b - c + ...` (or `a * b / c ...`) is one Chain node of operands
/// evaluated left to right in a loop (so 100,000 terms neither recurse in the parser, nor in the
/// evaluator, nor in the tree's destructor), a run of unary signs folds into one Negate, and a
/// member (`.x`) yields a number, so a second one is refused when parsed. The evaluator counts loop
/// passes and part uses (maxIterations: a loop that would pass the total is refused before its
/// first pass), boxes (maxBoxes) and the bytes of the script and its includes (maxBytes).
///
/// Cost: linear in the script's size for parsing; evaluation is linear in the statements executed
/// (loops and parts multiply, at most maxIterations times); rasterization is linear in the voxels
/// the boxes cover.

#include <voxnav/builders/box_script.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <voxnav/core/errors.h>

namespace voxnav {
namespace {

std::string nestedTooDeep(const std::string& what, int limit) {
  return what + " nested more than " + std::to_string(limit) + " deep (the limit of box scripts, kBoxScriptMaxDepth)";
}

// ----------------------------------------------------------------------------------------------
// Lexer

enum class Tok { Ident, Number, String, Punct, Newline, End };

struct Token {
  Tok kind = Tok::End;
  std::string text;  // identifier, string contents, punctuation character, or the number as written
  double number = 0.0;
  int line = 0, column = 0;
};

std::string describe(const Token& t) {
  switch (t.kind) {
    case Tok::Ident: return "'" + t.text + "'";
    case Tok::Number: return "number " + t.text;
    case Tok::String: return "string \"" + t.text + "\"";
    case Tok::Punct: return "'" + t.text + "'";
    case Tok::Newline: return "end of line";
    case Tok::End: return "end of file";
  }
  return "?";
}

std::vector<Token> tokenize(const std::string& text, const std::string& file, int maxDepth) {
  std::vector<Token> out;
  int line = 1, col = 1, depth = 0;
  std::size_t i = 0;
  auto error = [&](const std::string& msg, int l, int c) { throw InputError(file, msg, l, c); };
  while (i < text.size()) {
    const char ch = text[i];
    if (ch == '\n') {
      if (depth == 0 && !out.empty() && out.back().kind != Tok::Newline) {
        out.push_back({Tok::Newline, "", 0.0, line, col});
      }
      ++i, ++line, col = 1;
      continue;
    }
    if (ch == ' ' || ch == '\t' || ch == '\r') {
      ++i, ++col;
      continue;
    }
    if (ch == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    Token t;
    t.line = line;
    t.column = col;
    const std::size_t start = i;
    if (std::isalpha(static_cast<unsigned char>(ch)) || ch == '_') {
      while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) ++i;
      t.kind = Tok::Ident;
      t.text = text.substr(start, i - start);
    } else if (std::isdigit(static_cast<unsigned char>(ch)) ||
               (ch == '.' && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) ++i;
      if (i < text.size() && (text[i] == 'e' || text[i] == 'E') && i + 1 < text.size() &&
          (std::isdigit(static_cast<unsigned char>(text[i + 1])) ||
           ((text[i + 1] == '-' || text[i + 1] == '+') && i + 2 < text.size() &&
            std::isdigit(static_cast<unsigned char>(text[i + 2]))))) {
        i += 2;
        while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
      }
      const std::string digits = text.substr(start, i - start);
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(digits, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != digits.size()) error("malformed number '" + digits + "'", line, col);
      const std::size_t unitStart = i;
      while (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]))) ++i;
      const std::string unit = text.substr(unitStart, i - unitStart);
      if (unit.empty() || unit == "m") {
      } else if (unit == "cm") {
        v *= 0.01;
      } else if (unit == "mm") {
        v *= 0.001;
      } else if (unit == "ft") {
        v *= 0.3048;
      } else if (unit == "in") {
        v *= 0.0254;
      } else {
        error("unknown unit '" + unit + "' after " + digits + " (use m, cm, mm, ft or in)", line,
              col + static_cast<int>(unitStart - start));
      }
      t.kind = Tok::Number;
      t.number = v;
      t.text = text.substr(start, i - start);
    } else if (ch == '"') {
      ++i;
      while (i < text.size() && text[i] != '"' && text[i] != '\n') ++i;
      if (i >= text.size() || text[i] != '"') error("unterminated string", line, col);
      t.kind = Tok::String;
      t.text = text.substr(start + 1, i - start - 1);
      ++i;
    } else if (std::strchr("(),=+-*/.", ch) != nullptr) {
      ++i;
      t.kind = Tok::Punct;
      t.text = std::string(1, ch);
      if (ch == '(' && ++depth > maxDepth) error(nestedTooDeep("parentheses", maxDepth), line, col);
      if (ch == ')' && depth > 0) --depth;
    } else {
      const unsigned char uc = static_cast<unsigned char>(ch);
      std::ostringstream m;
      if (uc >= 0x20 && uc < 0x7f) m << "unexpected character '" << ch << "'";
      else m << "unexpected byte 0x" << std::hex << static_cast<int>(uc);
      error(m.str(), line, col);
    }
    col += static_cast<int>(i - start);
    out.push_back(t);
  }
  if (!out.empty() && out.back().kind != Tok::Newline) out.push_back({Tok::Newline, "", 0.0, line, col});
  out.push_back({Tok::End, "", 0.0, line, col});
  return out;
}

// ----------------------------------------------------------------------------------------------
// Syntax tree

struct Expr;
using ExprPtr = std::shared_ptr<const Expr>;

/// An operator of a Chain and where it stands.
struct ChainOp {
  char op = 0;
  int line = 0, column = 0;
};

struct Expr {
  /// Chain: items[0] ops[0] items[1] ops[1] ... left to right, all + and - or all * and /.
  /// Negate: op '-' negates items[0], op '+' only checks that it is not a string (an even run of signs).
  enum class Kind { Number, String, Variable, Vector, Negate, Chain, Member, Call } kind = Kind::Number;
  int line = 0, column = 0;
  double number = 0.0;
  std::string name;  // variable, string, member ("x"), function name
  char op = 0;
  std::vector<ExprPtr> items;
  std::vector<ChainOp> ops;  // Chain
};

std::shared_ptr<Expr> node(Expr::Kind kind, int line, int column) {
  auto e = std::make_shared<Expr>();
  e->kind = kind;
  e->line = line;
  e->column = column;
  return e;
}

struct Argument {
  std::string name;  // empty: positional
  ExprPtr value;
  int line = 0, column = 0;
};

struct Parameter {
  std::string name;
  ExprPtr defaultValue;  // may be null
};

struct Statement;
using Block = std::vector<Statement>;

struct Statement {
  enum class Kind { Grid, Let, Add, Sub, Use, Part, For, Include } kind;
  int line = 0, column = 0;
  std::string name;  // let: variable; add/sub: shape; use/part: part name; for: loop variable; include: path
  ExprPtr value;     // let
  std::vector<Argument> args;
  std::vector<Parameter> params;
  std::shared_ptr<Block> body;  // part, for
  ExprPtr from, to, step;       // for
};

// ----------------------------------------------------------------------------------------------
// Parser

class Parser {
 public:
  Parser(std::vector<Token> tokens, std::string file, int maxDepth)
      : t_(std::move(tokens)), file_(std::move(file)), maxDepth_(maxDepth) {}

  Block parseFile() {
    Block b = parseBlock(nullptr);
    if (peek().kind != Tok::End) {
      error(peek(), "'end' without an open 'part' or 'for'");
    }
    return b;
  }

 private:
  /// One level of nesting for as long as it lives, of blocks (`part`, `for`) or of parentheses
  /// (groups, vectors, calls), each counted on its own; past maxDepth an InputError at `at`.
  class Nesting {
   public:
    Nesting(Parser& p, const Token& at, bool block) : depth_(block ? p.blockDepth_ : p.parenDepth_) {
      if (++depth_ > p.maxDepth_) p.error(at, nestedTooDeep(block ? "blocks ('part', 'for')" : "parentheses", p.maxDepth_));
    }
    ~Nesting() { --depth_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    int& depth_;
  };

  const Token& peek(std::size_t k = 0) const { return t_[std::min(pos_ + k, t_.size() - 1)]; }
  const Token& next() { return t_[std::min(pos_++, t_.size() - 1)]; }
  bool isPunct(const char* p) const { return peek().kind == Tok::Punct && peek().text == p; }
  bool isIdent(const char* w) const { return peek().kind == Tok::Ident && peek().text == w; }
  [[noreturn]] void error(const Token& at, const std::string& msg) const {
    throw InputError(file_, msg, at.line, at.column);
  }
  void expectPunct(const char* p, const std::string& context) {
    if (!isPunct(p)) error(peek(), "expected '" + std::string(p) + "' " + context + ", found " + describe(peek()));
    next();
  }
  std::string expectIdent(const std::string& what) {
    if (peek().kind != Tok::Ident) error(peek(), "expected " + what + ", found " + describe(peek()));
    return next().text;
  }
  void expectEndOfStatement() {
    if (peek().kind == Tok::Newline) {
      next();
      return;
    }
    if (peek().kind == Tok::End) return;
    error(peek(), "expected end of line after the statement, found " + describe(peek()));
  }

  /// Statements until 'end' (when opener is set) or end of file.
  Block parseBlock(const Token* opener) {
    Block b;
    while (true) {
      while (peek().kind == Tok::Newline) next();
      if (peek().kind == Tok::End) {
        if (opener) {
          error(*opener, "'" + opener->text + "' at line " + std::to_string(opener->line) + " has no matching 'end'");
        }
        return b;
      }
      if (isIdent("end")) {
        if (!opener) return b;  // reported by the caller
        next();
        expectEndOfStatement();
        return b;
      }
      b.push_back(parseStatement());
    }
  }

  Statement parseStatement() {
    const Token& kw = peek();
    if (kw.kind != Tok::Ident) error(kw, "expected a statement, found " + describe(kw));
    Statement s;
    s.line = kw.line;
    s.column = kw.column;
    const std::string word = kw.text;
    next();
    if (word == "grid") {
      s.kind = Statement::Kind::Grid;
      s.args = parseArguments("grid");
    } else if (word == "let") {
      s.kind = Statement::Kind::Let;
      s.name = expectIdent("a variable name after 'let'");
      checkNotKeyword(t_[pos_ - 1]);
      expectPunct("=", "after the variable name");
      s.value = parseExpr();
    } else if (word == "add" || word == "sub") {
      s.kind = word == "add" ? Statement::Kind::Add : Statement::Kind::Sub;
      s.name = expectIdent("a shape after '" + word + "' (box or stairs)");
      s.args = parseArguments(s.name);
    } else if (word == "use") {
      s.kind = Statement::Kind::Use;
      s.name = expectIdent("a part name after 'use'");
      s.args = parseArguments(s.name);
    } else if (word == "part") {
      s.kind = Statement::Kind::Part;
      const Token& nameTok = peek();
      s.name = expectIdent("a part name after 'part'");
      checkNotKeyword(nameTok);
      expectPunct("(", "after the part name");
      if (!isPunct(")")) {
        while (true) {
          Parameter p;
          p.name = expectIdent("a parameter name");
          if (isPunct("=")) {
            next();
            p.defaultValue = parseExpr();
          }
          s.params.push_back(p);
          if (isPunct(",")) {
            next();
            continue;
          }
          break;
        }
      }
      expectPunct(")", "after the parameters");
      expectEndOfStatement();
      const Nesting level(*this, kw, true);
      s.body = std::make_shared<Block>(parseBlock(&kw));
      return s;
    } else if (word == "for") {
      s.kind = Statement::Kind::For;
      s.name = expectIdent("a loop variable after 'for'");
      expectPunct("=", "after the loop variable");
      s.from = parseExpr();
      if (!isIdent("to")) error(peek(), "expected 'to' in 'for', found " + describe(peek()));
      next();
      s.to = parseExpr();
      if (isIdent("step")) {
        next();
        s.step = parseExpr();
      }
      expectEndOfStatement();
      const Nesting level(*this, kw, true);
      s.body = std::make_shared<Block>(parseBlock(&kw));
      return s;
    } else if (word == "include") {
      s.kind = Statement::Kind::Include;
      if (peek().kind != Tok::String) error(peek(), "expected a file name in quotes after 'include', found " + describe(peek()));
      s.name = next().text;
    } else {
      error(kw, "unknown statement '" + word + "' (expected grid, let, add, sub, use, part, for, include or end)");
    }
    expectEndOfStatement();
    return s;
  }

  void checkNotKeyword(const Token& t) const {
    static const char* words[] = {"grid", "let", "add", "sub", "use", "part", "for", "to", "step", "end", "include"};
    for (const char* w : words) {
      if (t.text == w) error(t, "'" + t.text + "' is a keyword and cannot be used as a name");
    }
  }

  std::vector<Argument> parseArguments(const std::string& what) {
    expectPunct("(", "after '" + what + "'");
    std::vector<Argument> args;
    if (!isPunct(")")) {
      while (true) {
        Argument a;
        a.line = peek().line;
        a.column = peek().column;
        if (peek().kind == Tok::Ident && peek(1).kind == Tok::Punct && peek(1).text == "=") {
          a.name = next().text;
          next();
        }
        a.value = parseExpr();
        args.push_back(a);
        if (isPunct(",")) {
          next();
          continue;
        }
        break;
      }
    }
    expectPunct(")", "to close the arguments of '" + what + "'");
    return args;
  }

  ExprPtr parseExpr() { return parseChain("+-"); }
  /// A left-associative chain of the operators in `ops` ("+-": terms, "*/": factors) as one node,
  /// parsed in a loop: `1 + 1 + ...` of any length neither recurses nor builds a deep tree.
  ExprPtr parseChain(const char* ops) {
    const bool sum = ops[0] == '+';
    auto isOp = [&] { return peek().kind == Tok::Punct && peek().text.size() == 1 && std::strchr(ops, peek().text[0]); };
    ExprPtr first = sum ? parseChain("*/") : parseUnary();
    if (!isOp()) return first;
    auto chain = node(Expr::Kind::Chain, first->line, first->column);
    chain->items.push_back(first);
    while (isOp()) {
      const Token& op = next();
      chain->ops.push_back({op.text[0], op.line, op.column});
      chain->items.push_back(sum ? parseChain("*/") : parseUnary());
    }
    return chain;
  }
  /// Signs in a row fold into one Negate (op '-' for an odd number of minus signs, '+' for an even
  /// one, which still refuses a string): 100,000 of them are a loop, not a recursion.
  ExprPtr parseUnary() {
    if (!isPunct("-") && !isPunct("+")) return parsePostfix();
    const Token& first = peek();
    bool negate = false, minus = false;
    while (isPunct("-") || isPunct("+")) {
      if (next().text == "-") negate = !negate, minus = true;
    }
    ExprPtr operand = parsePostfix();
    if (!minus) return operand;
    auto e = node(Expr::Kind::Negate, first.line, first.column);
    e->op = negate ? '-' : '+';
    e->items.push_back(operand);
    return e;
  }
  ExprPtr parsePostfix() {
    ExprPtr e = parsePrimary();
    if (!isPunct(".")) return e;
    const Token& dot = next();
    auto m = node(Expr::Kind::Member, dot.line, dot.column);
    m->name = expectIdent("x, y or z after '.'");
    m->items.push_back(e);
    if (isPunct(".")) error(peek(), "'.' after '." + m->name + "': a member of a vector is a number, it has no members");
    return m;
  }
  ExprPtr parsePrimary() {
    const Token& t = peek();
    if (t.kind == Tok::Number) {
      next();
      auto e = node(Expr::Kind::Number, t.line, t.column);
      e->number = t.number;
      return e;
    }
    if (t.kind == Tok::String) {
      next();
      auto e = node(Expr::Kind::String, t.line, t.column);
      e->name = t.text;
      return e;
    }
    if (t.kind == Tok::Ident) {
      next();
      if (isPunct("(")) {  // function call
        const Nesting level(*this, peek(), false);
        next();
        auto call = node(Expr::Kind::Call, t.line, t.column);
        call->name = t.text;
        if (!isPunct(")")) {
          while (true) {
            call->items.push_back(parseExpr());
            if (!isPunct(",")) break;
            next();
          }
        }
        expectPunct(")", "to close the call of '" + t.text + "'");
        return call;
      }
      auto e = node(Expr::Kind::Variable, t.line, t.column);
      e->name = t.text;
      return e;
    }
    if (isPunct("(")) {
      const Nesting level(*this, t, false);
      next();
      ExprPtr first = parseExpr();
      if (isPunct(",")) {
        auto vec = node(Expr::Kind::Vector, t.line, t.column);
        vec->items.push_back(first);
        while (isPunct(",")) {
          next();
          vec->items.push_back(parseExpr());
        }
        expectPunct(")", "to close the vector");
        if (vec->items.size() != 3) {
          error(t, "a vector has 3 components (x, y, z), this one has " + std::to_string(vec->items.size()));
        }
        return vec;
      }
      expectPunct(")", "to close the parenthesis");
      return first;
    }
    error(t, "expected a value (number, variable, vector or string), found " + describe(t));
  }

  std::vector<Token> t_;
  std::string file_;
  std::size_t pos_ = 0;
  int maxDepth_ = kBoxScriptMaxDepth;
  int blockDepth_ = 0, parenDepth_ = 0;
};

// ----------------------------------------------------------------------------------------------
// Evaluator

struct Value {
  enum class Kind { Number, Vector, String } kind = Kind::Number;
  double number = 0.0;
  Eigen::Vector3d vec{0, 0, 0};
  std::string text;
  static Value num(double v) { return Value{Kind::Number, v, {0, 0, 0}, {}}; }
  static Value vector(const Eigen::Vector3d& v) { return Value{Kind::Vector, 0.0, v, {}}; }
  static Value str(std::string s) { return Value{Kind::String, 0.0, {0, 0, 0}, std::move(s)}; }
};

const char* kindName(Value::Kind k) {
  switch (k) {
    case Value::Kind::Number: return "a number";
    case Value::Kind::Vector: return "a vector";
    case Value::Kind::String: return "a string";
  }
  return "?";
}

struct PartDef {
  const Statement* statement;
  std::string file;
};

class Evaluator {
 public:
  Evaluator(BoxProgram& program, BoxScriptReader reader, const BoxScriptLimits& limits)
      : program_(program), reader_(std::move(reader)), limits_(limits) {
    frames_.emplace_back();
  }

  /// Counts the bytes of a file about to be run against maxBytes; the InputError names `file` at
  /// line:column (the include statement, or 0:0 for the script itself).
  void countBytes(std::size_t bytes, const std::string& file, int line, int column) {
    bytes_ += bytes;
    if (bytes_ > limits_.maxBytes) {
      error(file, line, column,
            "the script and its includes hold more than " + std::to_string(limits_.maxBytes) + " bytes (" +
                std::to_string(bytes_) + " so far; the limit of box scripts, kBoxScriptMaxBytes)");
    }
  }

  void runFile(const std::string& text, const std::string& file, int depth) {
    if (std::find(includeStack_.begin(), includeStack_.end(), file) != includeStack_.end()) {
      std::string chain;
      for (const auto& f : includeStack_) chain += f + " -> ";
      throw InputError(includeStack_.back(), "include cycle: " + chain + file, includeLine_, includeColumn_);
    }
    if (depth > 32) throw InputError(file, "includes nested more than 32 deep");
    includeStack_.push_back(file);
    if (std::find(program_.files.begin(), program_.files.end(), file) == program_.files.end()) {
      program_.files.push_back(file);
    }
    auto block = std::make_shared<Block>(Parser(tokenize(text, file, limits_.maxDepth), file, limits_.maxDepth).parseFile());
    blocks_.push_back(block);  // parts keep pointers into it
    run(*block, file, depth);
    includeStack_.pop_back();
  }

 private:
  [[noreturn]] void error(const std::string& file, int line, int column, const std::string& msg) const {
    throw InputError(file, msg, line, column);
  }

  /// One level of nesting when run (a loop, a part use, an include) for as long as it lives.
  class Nesting {
   public:
    Nesting(Evaluator& ev, const Statement& s, const std::string& file) : ev_(ev) {
      if (++ev_.depth_ > ev_.limits_.maxDepth) {
        ev_.error(file, s.line, s.column, nestedTooDeep("loops, part uses and includes (when run)", ev_.limits_.maxDepth));
      }
    }
    ~Nesting() { --ev_.depth_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Evaluator& ev_;
  };

  /// Counts `n` loop passes or part uses against maxIterations, before they run.
  void countIterations(double n, const std::string& file, const Statement& s) {
    const double left = static_cast<double>(limits_.maxIterations - iterations_);
    if (n > left) {
      error(file, s.line, s.column,
            "the script would run more than " + std::to_string(limits_.maxIterations) +
                " loop passes and part uses (the limit of box scripts, kBoxScriptMaxIterations; " +
                std::to_string(iterations_) + " run before this " + (s.kind == Statement::Kind::For ? "loop" : "use") +
                ", which adds " + formatCount(n) + ")");
    }
    iterations_ += static_cast<std::size_t>(n);
  }
  static std::string formatCount(double n) {
    std::ostringstream m;
    m << std::setprecision(15) << n;
    return m.str();
  }

  void run(const Block& block, const std::string& file, int depth) {
    for (const Statement& s : block) execute(s, file, depth);
  }

  void execute(const Statement& s, const std::string& file, int depth) {
    switch (s.kind) {
      case Statement::Kind::Grid: defineGrid(s, file); break;
      case Statement::Kind::Let: frames_.back()[s.name] = eval(*s.value, file); break;
      case Statement::Kind::Add:
      case Statement::Kind::Sub: shape(s, file); break;
      case Statement::Kind::Part:
        if (frames_.size() > 1) error(file, s.line, s.column, "parts are defined at the top level, not inside a part");
        parts_[s.name] = PartDef{&s, file};
        break;
      case Statement::Kind::Use: usePart(s, file, depth); break;
      case Statement::Kind::For: loop(s, file, depth); break;
      case Statement::Kind::Include: {
        const std::filesystem::path base = std::filesystem::path(file).parent_path();
        const std::filesystem::path target = std::filesystem::path(s.name).is_absolute() ? std::filesystem::path(s.name)
                                                                                           : base / s.name;
        const std::optional<std::string> text = reader_(target.lexically_normal().string());
        if (!text) {
          error(file, s.line, s.column, "cannot open included file '" + target.string() + "' (a missing file, or not a regular file)");
        }
        countBytes(text->size(), file, s.line, s.column);
        const Nesting level(*this, s, file);
        includeLine_ = s.line;
        includeColumn_ = s.column;
        runFile(*text, target.lexically_normal().string(), depth + 1);
        break;
      }
    }
  }

  /// Binds call arguments to names: positional first, then named; missing names get defaults.
  std::map<std::string, Value> bind(const std::vector<Argument>& args, const std::vector<Parameter>& params,
                                    const std::string& what, const std::string& file, int line, int column) {
    std::map<std::string, Value> out;
    std::size_t positional = 0;
    bool sawNamed = false;
    for (const Argument& a : args) {
      std::string name;
      if (a.name.empty()) {
        if (sawNamed) error(file, a.line, a.column, "positional argument after a named one in '" + what + "'");
        if (positional >= params.size()) {
          error(file, a.line, a.column,
                "'" + what + "' takes " + std::to_string(params.size()) + " arguments, got " +
                    std::to_string(args.size()));
        }
        name = params[positional++].name;
      } else {
        sawNamed = true;
        name = a.name;
        const bool known = std::any_of(params.begin(), params.end(), [&](const Parameter& p) { return p.name == name; });
        if (!known) {
          std::string list;
          for (const auto& p : params) list += (list.empty() ? "" : ", ") + p.name;
          error(file, a.line, a.column, "'" + what + "' has no argument '" + name + "' (it takes " + list + ")");
        }
      }
      if (out.count(name)) error(file, a.line, a.column, "argument '" + name + "' of '" + what + "' given twice");
      out[name] = eval(*a.value, file);
    }
    for (const Parameter& p : params) {
      if (out.count(p.name)) continue;
      if (!p.defaultValue) error(file, line, column, "'" + what + "' needs the argument '" + p.name + "'");
      out[p.name] = eval(*p.defaultValue, file);
    }
    return out;
  }

  static std::vector<Parameter> builtinParams(std::initializer_list<const char*> names) {
    std::vector<Parameter> ps;
    for (const char* n : names) ps.push_back({n, nullptr});
    return ps;
  }

  double number(const Value& v, const std::string& what, const std::string& file, int line, int column) const {
    if (v.kind != Value::Kind::Number) error(file, line, column, "'" + what + "' must be a number, got " + kindName(v.kind));
    return v.number;
  }
  Eigen::Vector3d vector(const Value& v, const std::string& what, const std::string& file, int line, int column) const {
    if (v.kind != Value::Kind::Vector) {
      error(file, line, column, "'" + what + "' must be a vector (x, y, z), got " + kindName(v.kind));
    }
    return v.vec;
  }

  void defineGrid(const Statement& s, const std::string& file) {
    if (gridDefined_) error(file, s.line, s.column, "the grid is defined twice (first at line " + std::to_string(gridLine_) + ")");
    std::vector<Parameter> ps = builtinParams({"size", "dims", "voxel"});
    ps.push_back({"origin", std::make_shared<Expr>(Expr{Expr::Kind::Vector, 0, 0, 0.0, "", 0,
                                                        {num0(), num0(), num0()}, {}})});
    // size and dims are alternatives: give both a placeholder default and check which was given.
    ps[0].defaultValue = ps[1].defaultValue = std::make_shared<Expr>(Expr{Expr::Kind::String, 0, 0, 0.0, "", 0, {}, {}});
    auto a = bind(s.args, ps, "grid", file, s.line, s.column);
    const bool haveSize = a["size"].kind != Value::Kind::String;
    const bool haveDims = a["dims"].kind != Value::Kind::String;
    if (haveSize == haveDims) error(file, s.line, s.column, "grid needs exactly one of 'size' (metres) or 'dims' (voxels)");
    const double voxel = number(a["voxel"], "voxel", file, s.line, s.column);
    if (!(voxel > 0.0) || !std::isfinite(voxel)) error(file, s.line, s.column, "grid: 'voxel' must be > 0");
    GridGeometry g;
    g.voxelSize = voxel;
    g.origin = vector(a["origin"], "origin", file, s.line, s.column);
    if (!g.origin.allFinite()) error(file, s.line, s.column, "grid: 'origin' must be finite");
    const Eigen::Vector3d extent = vector(haveSize ? a["size"] : a["dims"], haveSize ? "size" : "dims", file, s.line, s.column);
    for (int k = 0; k < 3; ++k) {
      const double n = haveSize ? extent[k] / voxel : extent[k];
      const double r = std::round(n);
      if (std::abs(n - r) > 1e-6 * std::max(1.0, std::abs(n)) || r < 1.0 || r > 1e6) {
        std::ostringstream m;
        if (haveSize) m << "grid: size " << "xyz"[k] << " = " << extent[k] << " m is not a positive whole number of " << voxel << " m voxels";
        else m << "grid: dims " << "xyz"[k] << " = " << extent[k] << " is not a positive whole number (at most 1000000)";
        error(file, s.line, s.column, m.str());
      }
      g.dims[k] = static_cast<int>(r);
    }
    // At the grid statement, before any box: a grid that would not fit is refused here (exit 4).
    (void)checkedGridDims(g.dims.cast<double>(), "the grid of " + file + ":" + std::to_string(s.line));
    program_.geometry = g;
    gridDefined_ = true;
    gridLine_ = s.line;
  }
  static ExprPtr num0() { return std::make_shared<Expr>(Expr{Expr::Kind::Number, 0, 0, 0.0, "", 0, {}, {}}); }

  void emit(bool subtract, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::string& file, const Statement& s) {
    if (!a.allFinite() || !b.allFinite()) error(file, s.line, s.column, "box corners must be finite");
    if (program_.operations.size() >= limits_.maxBoxes) {
      error(file, s.line, s.column,
            "the script makes more than " + std::to_string(limits_.maxBoxes) +
                " boxes (the limit of box scripts, kBoxScriptMaxBoxes)");
    }
    program_.operations.push_back({subtract, a.cwiseMin(b), a.cwiseMax(b), SourceLocation{file, s.line, s.column}});
  }

  void shape(const Statement& s, const std::string& file) {
    if (!gridDefined_) {
      error(file, s.line, s.column, "'" + std::string(s.kind == Statement::Kind::Add ? "add" : "sub") +
                                        "' before 'grid': define the grid first");
    }
    const bool subtract = s.kind == Statement::Kind::Sub;
    if (s.name == "box") {
      auto a = bind(s.args, builtinParams({"min", "max"}), "box", file, s.line, s.column);
      const Eigen::Vector3d lo = vector(a["min"], "min", file, s.line, s.column);
      const Eigen::Vector3d hi = vector(a["max"], "max", file, s.line, s.column);
      if (!lo.allFinite() || !hi.allFinite()) error(file, s.line, s.column, "box corners must be finite");
      emit(subtract, lo, hi, file, s);
    } else if (s.name == "stairs") {
      auto a = bind(s.args, builtinParams({"start", "direction", "rise", "tread", "width", "count"}), "stairs", file,
                    s.line, s.column);
      const Eigen::Vector3d start = vector(a["start"], "start", file, s.line, s.column);
      if (a["direction"].kind != Value::Kind::String) {
        error(file, s.line, s.column, "'direction' must be a string: \"+x\", \"-x\", \"+y\" or \"-y\"");
      }
      const std::string dir = a["direction"].text;
      const double rise = number(a["rise"], "rise", file, s.line, s.column);
      const double tread = number(a["tread"], "tread", file, s.line, s.column);
      const double width = number(a["width"], "width", file, s.line, s.column);
      const double countD = number(a["count"], "count", file, s.line, s.column);
      if (dir != "+x" && dir != "-x" && dir != "+y" && dir != "-y") {
        error(file, s.line, s.column, "stairs: unknown direction \"" + dir + "\" (expected \"+x\", \"-x\", \"+y\" or \"-y\")");
      }
      if (!(rise > 0) || !(tread > 0) || !(width > 0)) error(file, s.line, s.column, "stairs: rise, tread and width must be > 0");
      if (countD < 1 || countD != std::floor(countD) || countD > 10000) {
        error(file, s.line, s.column, "stairs: count must be a whole number >= 1");
      }
      const int count = static_cast<int>(countD);
      const int axis = dir[1] == 'x' ? 0 : 1;
      const int across = 1 - axis;
      const double sign = dir[0] == '+' ? 1.0 : -1.0;
      // Step k (1-based) is a solid block from the start height up to k * rise, one tread long.
      for (int k = 1; k <= count; ++k) {
        Eigen::Vector3d p = start, q = start;
        p[axis] = start[axis] + sign * (k - 1) * tread;
        q[axis] = start[axis] + sign * k * tread;
        q[across] = start[across] + width;
        q.z() = start.z() + k * rise;
        emit(subtract, p, q, file, s);
      }
    } else if (parts_.count(s.name)) {
      error(file, s.line, s.column, "'" + s.name + "' is a part: invoke it with 'use " + s.name + "(...)'");
    } else {
      error(file, s.line, s.column, "unknown shape '" + s.name + "' (expected box or stairs)");
    }
  }

  void usePart(const Statement& s, const std::string& file, int depth) {
    auto it = parts_.find(s.name);
    if (it == parts_.end()) error(file, s.line, s.column, "unknown part '" + s.name + "' (define it with 'part' before use)");
    if (depth > 64) error(file, s.line, s.column, "parts nested more than 64 deep (recursion?)");
    countIterations(1.0, file, s);
    const Nesting level(*this, s, file);
    const Statement& def = *it->second.statement;
    auto bound = bind(s.args, def.params, s.name, file, s.line, s.column);
    frames_.push_back(std::move(bound));
    run(*def.body, it->second.file, depth + 1);
    frames_.pop_back();
  }

  void loop(const Statement& s, const std::string& file, int depth) {
    const double from = number(eval(*s.from, file), "from", file, s.line, s.column);
    const double to = number(eval(*s.to, file), "to", file, s.line, s.column);
    const double step = s.step ? number(eval(*s.step, file), "step", file, s.line, s.column) : 1.0;
    if (step == 0.0 || !std::isfinite(step)) error(file, s.line, s.column, "for: step must not be 0");
    const double n = std::floor((to - from) / step + 1e-9) + 1.0;
    if (!std::isfinite(n)) error(file, s.line, s.column, "for: the bounds and the step must give a finite number of passes");
    if (n > 1e6) error(file, s.line, s.column, "for: more than a million iterations");
    if (n < 1.0) return;
    countIterations(n, file, s);
    const Nesting level(*this, s, file);
    for (long k = 0; k < static_cast<long>(n); ++k) {
      frames_.back()[s.name] = Value::num(from + static_cast<double>(k) * step);
      run(*s.body, file, depth);
    }
  }

  const Value* lookup(const std::string& name) const {
    auto& local = frames_.back();
    if (auto it = local.find(name); it != local.end()) return &it->second;
    auto& global = frames_.front();
    if (auto it = global.find(name); it != global.end()) return &it->second;
    return nullptr;
  }

  Value eval(const Expr& e, const std::string& file) {
    switch (e.kind) {
      case Expr::Kind::Number: return Value::num(e.number);
      case Expr::Kind::String: return Value::str(e.name);
      case Expr::Kind::Variable: {
        const Value* v = lookup(e.name);
        if (!v) error(file, e.line, e.column, "undefined variable '" + e.name + "'");
        return *v;
      }
      case Expr::Kind::Vector: {
        Eigen::Vector3d v;
        for (int k = 0; k < 3; ++k) v[k] = number(eval(*e.items[k], file), "vector component", file, e.items[k]->line, e.items[k]->column);
        return Value::vector(v);
      }
      case Expr::Kind::Negate: {
        Value v = eval(*e.items[0], file);
        if (v.kind == Value::Kind::String) error(file, e.line, e.column, "cannot negate a string");
        if (e.op == '-') {
          v.number = -v.number;
          v.vec = -v.vec;
        }
        return v;
      }
      case Expr::Kind::Member: {
        const Value v = eval(*e.items[0], file);
        if (v.kind != Value::Kind::Vector) error(file, e.line, e.column, "'." + e.name + "' needs a vector, got " + kindName(v.kind));
        if (e.name == "x") return Value::num(v.vec.x());
        if (e.name == "y") return Value::num(v.vec.y());
        if (e.name == "z") return Value::num(v.vec.z());
        error(file, e.line, e.column, "a vector has members x, y and z, not '" + e.name + "'");
      }
      case Expr::Kind::Chain: {
        Value acc = eval(*e.items[0], file);
        for (std::size_t k = 0; k < e.ops.size(); ++k) acc = binary(e.ops[k], acc, eval(*e.items[k + 1], file), file);
        return acc;
      }
      case Expr::Kind::Call: return call(e, file);
    }
    error(file, e.line, e.column, "internal: unknown expression");
  }

  Value binary(const ChainOp& e, const Value& a, const Value& b, const std::string& file) const {
    using K = Value::Kind;
    if (a.kind == K::String || b.kind == K::String) error(file, e.line, e.column, std::string("cannot apply '") + e.op + "' to a string");
    auto divide = [&](double d) {
      if (d == 0.0) error(file, e.line, e.column, "division by zero");
      return d;
    };
    if (a.kind == K::Number && b.kind == K::Number) {
      switch (e.op) {
        case '+': return Value::num(a.number + b.number);
        case '-': return Value::num(a.number - b.number);
        case '*': return Value::num(a.number * b.number);
        default: return Value::num(a.number / divide(b.number));
      }
    }
    if (a.kind == K::Vector && b.kind == K::Vector) {
      if (e.op == '+') return Value::vector(a.vec + b.vec);
      if (e.op == '-') return Value::vector(a.vec - b.vec);
      error(file, e.line, e.column, std::string("cannot apply '") + e.op + "' to two vectors (only + and -)");
    }
    // vector with number: scaling only
    if (e.op == '*') return Value::vector(a.kind == K::Vector ? a.vec * b.number : b.vec * a.number);
    if (e.op == '/' && a.kind == K::Vector) return Value::vector(a.vec / divide(b.number));
    error(file, e.line, e.column, std::string("cannot apply '") + e.op + "' to a vector and a number (only * and /)");
  }

  Value call(const Expr& e, const std::string& file) {
    std::vector<double> args;
    for (const auto& item : e.items) args.push_back(number(eval(*item, file), e.name + " argument", file, item->line, item->column));
    auto need = [&](std::size_t n) {
      if (args.size() != n) {
        error(file, e.line, e.column, "'" + e.name + "' takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s") +
                                          ", got " + std::to_string(args.size()));
      }
    };
    if (e.name == "min" || e.name == "max") {
      if (args.empty()) error(file, e.line, e.column, "'" + e.name + "' needs at least one argument");
      return Value::num(e.name == "min" ? *std::min_element(args.begin(), args.end()) : *std::max_element(args.begin(), args.end()));
    }
    if (e.name == "abs") return need(1), Value::num(std::abs(args[0]));
    if (e.name == "floor") return need(1), Value::num(std::floor(args[0]));
    if (e.name == "ceil") return need(1), Value::num(std::ceil(args[0]));
    if (e.name == "round") return need(1), Value::num(std::round(args[0]));
    if (e.name == "sqrt") {
      need(1);
      if (args[0] < 0) error(file, e.line, e.column, "sqrt of a negative number");
      return Value::num(std::sqrt(args[0]));
    }
    error(file, e.line, e.column, "unknown function '" + e.name + "' (expected min, max, abs, floor, ceil, round or sqrt)");
  }

 public:
  bool gridDefined() const { return gridDefined_; }

 private:
  BoxProgram& program_;
  BoxScriptReader reader_;
  std::vector<std::map<std::string, Value>> frames_;  // [0] global, back() current part call
  std::map<std::string, PartDef> parts_;
  std::vector<std::shared_ptr<Block>> blocks_;
  std::vector<std::string> includeStack_;
  int includeLine_ = 0, includeColumn_ = 0;
  BoxScriptLimits limits_;
  std::size_t iterations_ = 0;  // loop passes and part uses so far
  std::size_t bytes_ = 0;       // of the script and the files it included so far
  int depth_ = 0;               // loops, part uses and includes being run, one inside another
  bool gridDefined_ = false;
  int gridLine_ = 0;
};

}  // namespace

BoxProgram evaluateBoxScript(const std::string& text, const std::string& name, const BoxScriptReader& reader,
                             const BoxScriptLimits& limits) {
  BoxProgram program;
  // Without a reader no file can be read: every include fails with "cannot open included file".
  Evaluator ev(program, reader ? reader : BoxScriptReader([](const std::string&) { return std::optional<std::string>(); }),
               limits);
  ev.countBytes(text.size(), name, 0, 0);
  ev.runFile(text, name, 0);
  if (!ev.gridDefined()) throw InputError(name, "the script defines no grid (add a 'grid(...)' statement)");
  return program;
}

BoxProgram evaluateBoxScriptFile(const std::string& path, const BoxScriptReader& reader, const BoxScriptLimits& limits) {
  if (!reader) throw std::invalid_argument("evaluateBoxScriptFile: no reader for " + path + " (io::tryReadTextFile reads files)");
  const std::optional<std::string> text = reader(path);
  if (!text) throw InputError(path, "cannot open box script (a missing file, or not a regular file)");
  return evaluateBoxScript(*text, path, reader, limits);
}

VoxelModel rasterizeBoxes(const BoxProgram& program, std::size_t* clippedBoxes) {
  const GridGeometry& g = program.geometry;
  VoxelModel model(g, kAir);
  std::size_t clipped = 0;
  for (const BoxOperation& op : program.operations) {
    if (!op.min.allFinite() || !op.max.allFinite()) {
      throw std::invalid_argument("rasterizeBoxes: the box of " + op.where.file + ":" + std::to_string(op.where.line) +
                                  " has corners that are not finite");
    }
    // Voxel i is inside when its centre o + (i + 0.5) s lies in [min, max):
    // i >= (min - o)/s - 0.5 and i < (max - o)/s - 0.5. The tiny epsilon keeps edges that sit
    // exactly on voxel boundaries (0.2 / 0.05 = 3.9999999) on the intended side.
    Eigen::Vector3i lo, hi;
    bool outside = false;
    for (int a = 0; a < 3; ++a) {
      const double l = std::ceil((op.min[a] - g.origin[a]) / g.voxelSize - 0.5 - 1e-9);
      const double h = std::ceil((op.max[a] - g.origin[a]) / g.voxelSize - 0.5 - 1e-9);
      if (l < 0 || h > g.dims[a]) outside = true;
      lo[a] = static_cast<int>(std::clamp(l, 0.0, static_cast<double>(g.dims[a])));
      hi[a] = static_cast<int>(std::clamp(h, 0.0, static_cast<double>(g.dims[a])));
    }
    if (outside) ++clipped;
    if (lo.x() >= hi.x() || lo.y() >= hi.y() || lo.z() >= hi.z()) continue;
    const std::uint8_t v = op.subtract ? kAir : kHard;
    const auto run = static_cast<std::size_t>(hi.x() - lo.x());
    for (int z = lo.z(); z < hi.z(); ++z) {
      for (int y = lo.y(); y < hi.y(); ++y) std::memset(model.data() + g.index(lo.x(), y, z), v, run);
    }
  }
  if (clippedBoxes) *clippedBoxes = clipped;
  return model;
}

void BoxScriptBuilder::validate() const {
  if (!haveFile_ && !haveText_) fail("no script; call setInputFile() or setScript() first");
  if (haveFile_ && path_.empty()) badParameter("path", "(of setInputFile) is empty: give the box script's file");
  if (haveFile_ && !reader_) fail("no reader for " + path_ + "; pass one to setInputFile() (io::tryReadTextFile reads files)");
}

void BoxScriptBuilder::compute(VoxelModel& model) {
  validate();
  program_ = haveText_ ? evaluateBoxScript(text_, path_, reader_) : evaluateBoxScriptFile(path_, reader_);
  model = rasterizeBoxes(program_, &clipped_);
}

}  // namespace voxnav
