// Preprocessor: ANSI-C style, at the token level. Pulls tokens from a stack of Lexers (one per
// #include level), handles directives (#include, #define with # and ##, #undef, #if/#ifdef/
// #ifndef/#elif/#else/#endif with defined(), #line, #pragma, #error, #warning), expands macros
// (recursion stops by "painting" a macro's own name inside its expansion) and hands the parser a
// flat token stream. Each token's loc stays the place the user wrote: a token from a macro body
// gets the location of the outermost macro invocation. Limits (include depth, expansion size,
// argument nesting) become errors, never hangs.
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "diag_engine.h"
#include "lexer.h"
#include "source.h"
#include "token.h"

namespace giles {

class Preprocessor {
 public:
  Preprocessor(SourceManager& sm, DiagEngine& diags, const Options& opts);
  // Starts on a file read from disk; false (and an error) if it cannot be read.
  bool enter_file(const std::string& path);
  void enter_buffer(std::string text, std::string name);
  // The next fully preprocessed token; Eof at the end (or after a fatal limit).
  Token next();
  // Preprocesses everything and returns the text (giles -E), with #line markers.
  std::string run_to_text();

 private:
  struct Macro {
    bool function_like = false;
    bool variadic = false;
    std::vector<std::string> params;
    std::vector<Token> body;
    SourceLoc loc;
  };
  struct FileInput {
    uint32_t file;
    std::unique_ptr<Lexer> lexer;
    std::string dir;
    size_t cond_base;
    std::vector<Token> pending;  // the token that ended a directive line (read ahead)
    bool ended = false;          // the lexer reached the end; popped on the next read
  };
  struct Buffer {
    std::vector<Token> toks;
    size_t pos = 0;
    std::string macro;  // re-enabled when the buffer is exhausted; empty for none
    bool sentinel = false;  // an argument being pre-expanded: yields Eof instead of popping
  };
  struct Cond {
    bool active;         // this branch is being compiled
    bool taken;          // some branch of this #if has been taken
    bool else_seen;
    bool parent_active;
    SourceLoc loc;
  };
  struct Raw {
    Token t;
    bool from_file = false;
    bool file_end = false;  // end of one (included) file: not the end of the input
  };

  Raw next_raw();
  void push_back(Raw r) { lookahead_.push_back(std::move(r)); }
  bool active() const { return force_active_ > 0 || conds_.empty() || conds_.back().active; }
  std::vector<Token> directive_line();
  void directive(const Token& hash);
  void do_define(const Token& at, std::vector<Token>& line);
  void do_include(const Token& at, std::vector<Token>& line);
  void do_line(const Token& at, std::vector<Token>& line);
  bool eval_if(const Token& at, std::vector<Token>& line);
  bool expand_macro(const Token& name, const Macro& m);
  bool collect_args(const Token& name, const Macro& m, std::vector<std::vector<Token>>& args);
  std::vector<Token> expand_tokens(std::vector<Token> toks);
  void push_file(uint32_t file, std::string dir);

  SourceManager& sm_;
  DiagEngine& diags_;
  const Options& opts_;
  std::vector<FileInput> files_;
  std::vector<Buffer> buffers_;
  std::vector<Raw> lookahead_;
  std::vector<Cond> conds_;
  std::unordered_map<std::string, std::shared_ptr<const Macro>> macros_;
  std::unordered_map<std::string, int> active_macros_;
  size_t expanded_tokens_ = 0;
  int arg_depth_ = 0;
  bool fatal_ = false;
  int force_active_ = 0;  // > 0 while expanding a token list (#if, #include, arguments)
};

}  // namespace giles
