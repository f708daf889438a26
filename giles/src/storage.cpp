// The storage pass (see storage.h): one block tree of the structured code, then value and
// control dependence to a fixed point.
#include "storage.h"

#include <map>
#include <string>

#include "op_table.h"

namespace giles {

namespace {

// Operand roles per opcode: 'w' written, 'm' read and written in place, 'r' read, '-' other.
const std::map<std::string, std::string>& roles() {
  static const std::map<std::string, std::string> m = [] {
    std::map<std::string, std::string> r;
    for (const auto& [name, sig] : op_signatures()) {
      std::string s;
      for (char c : sig) {
        if (c == '*') continue;
        s += (c == 'w' || c == 'r' || c == 'm') ? c : '-';
      }
      r[name] = s;
    }
    return r;
  }();
  return m;
}

enum class BlockKind { Root, If, Loop, LoopBody, Func, Light, Illuminance };

struct Block {
  BlockKind kind = BlockKind::Root;
  size_t begin = 0, end = 0;
  int parent = -1;
  int cond = -1;           // the condition symbol of an if or loop
  size_t body = 0, step = 0;  // loops
  bool diverged = false;   // a break/continue/return left it with a partial mask
};

bool loop_like(BlockKind k) { return k == BlockKind::Loop || k == BlockKind::Illuminance; }

class Pass {
 public:
  Pass(Program& p, const StorageInfo& i) : prog_(p), info_(i) {}

  std::vector<StorageFinding> run() {
    build_blocks();
    vary_.resize(prog_.syms.size());
    for (size_t s = 0; s < prog_.syms.size(); ++s) vary_[s] = prog_.syms[s].varying;
    // Each round: the masks from the current storage, then one sweep over the code. Storage only
    // grows, so this ends; a round that changes nothing is the fixed point.
    for (bool changed = true; changed;) {
      masks();
      changed = sweep();
    }
    for (size_t s = 0; s < prog_.syms.size(); ++s) prog_.syms[s].varying = vary_[s];
    return findings();
  }

 private:
  bool sym_ok(int s) const { return s >= 0 && static_cast<size_t>(s) < vary_.size(); }
  bool varying(int s) const { return sym_ok(s) && vary_[static_cast<size_t>(s)]; }

  void open(BlockKind k, size_t begin, size_t end, int cond, std::vector<int>& stack) {
    if (end < begin || end > prog_.code.size()) return;  // malformed (after errors): no block
    Block b;
    b.kind = k;
    b.begin = begin;
    b.end = end;
    b.parent = stack.back();
    b.cond = cond;
    blocks_.push_back(b);
    stack.push_back(static_cast<int>(blocks_.size() - 1));
  }

  void build_blocks() {
    const auto& code = prog_.code;
    blocks_.push_back(Block{BlockKind::Root, 0, code.size(), -1, -1, 0, 0, false});
    inner_.assign(code.size() + 1, 0);
    std::vector<int> stack{0};
    auto label = [&](const Instr& in, size_t k) {
      return k < in.ops.size() ? static_cast<size_t>(std::max(0, in.ops[k].value)) : 0;
    };
    for (size_t pc = 0; pc <= code.size(); ++pc) {
      while (stack.size() > 1 && pc >= blocks_[static_cast<size_t>(stack.back())].end) stack.pop_back();
      const Block& top = blocks_[static_cast<size_t>(stack.back())];
      if (top.kind == BlockKind::Loop && pc == top.body && top.body < top.step)
        open(BlockKind::LoopBody, top.body, top.step, -1, stack);
      inner_[pc] = stack.back();
      if (pc == code.size()) break;
      const Instr& in = code[pc];
      const std::string& op = in.op;
      int c = !in.ops.empty() && in.ops[0].kind == Operand::Sym ? in.ops[0].value : -1;
      if (op == "if") {
        open(BlockKind::If, pc + 1, label(in, 2), c, stack);
      } else if (op == "loop") {
        size_t n = stack.size();
        open(BlockKind::Loop, pc + 1, label(in, 3), c, stack);
        if (stack.size() > n) {
          blocks_.back().body = label(in, 1);
          blocks_.back().step = label(in, 2);
        }
      } else if (op == "fnenter") {
        open(BlockKind::Func, pc + 1, label(in, 1), -1, stack);
      } else if (op.rfind("illuminance", 0) == 0) {
        open(BlockKind::Illuminance, pc + 1, label(in, in.ops.size() - 1), -1, stack);
      } else if (op.rfind("illuminate", 0) == 0 || op.rfind("solar", 0) == 0) {
        open(BlockKind::Light, pc + 1, label(in, in.ops.size() - 1), -1, stack);
      } else if (op == "break" || op == "continue" || op == "return") {
        jumps_.push_back(pc);
      }
    }
  }

  // A block's own mask is partial when its condition is varying, in a lighting construct, or
  // after a jump not all of its points took.
  bool partial(const Block& b) const {
    return b.diverged || varying(b.cond) || b.kind == BlockKind::Light ||
           b.kind == BlockKind::Illuminance;
  }

  // Marks the blocks that jumps leave with a partial mask: a jump diverges when a block between
  // it and its target has a partial mask. A break leaves its whole loop partial (the next
  // iterations run with fewer points), a continue the rest of the loop body, a return the rest of
  // the function (the whole body, conservatively). Marks can make further jumps diverge.
  void masks() {
    for (bool changed = true; changed;) {
      changed = false;
      for (size_t pc : jumps_) {
        const Instr& in = prog_.code[pc];
        bool ret = in.op == "return";
        int levels = ret ? 0 : (in.ops.empty() ? 1 : in.ops[0].value);
        bool part = false;
        int body = -1;  // the LoopBody just inside the target (continue)
        int target = -1;
        for (int b = inner_[pc]; b >= 0; b = blocks_[static_cast<size_t>(b)].parent) {
          const Block& bl = blocks_[static_cast<size_t>(b)];
          if (ret ? bl.kind == BlockKind::Func : (loop_like(bl.kind) && --levels == 0)) {
            target = b;
            break;
          }
          if (bl.kind == BlockKind::LoopBody) body = b;
          if (partial(bl)) part = true;
        }
        if (target < 0 || !part) continue;
        int mark = target;
        if (in.op == "continue" && body >= 0 && blocks_[static_cast<size_t>(body)].parent == target) mark = body;
        Block& m = blocks_[static_cast<size_t>(mark)];
        if (!m.diverged) {
          m.diverged = true;
          changed = true;
        }
      }
    }
    eff_.assign(blocks_.size(), 0);
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const Block& b = blocks_[k];
      eff_[k] = partial(b) || (b.parent >= 0 && eff_[static_cast<size_t>(b.parent)]);
    }
  }

  // Calls the function with (operand index, written, value-dependent) for each symbol operand.
  template <class F>
  void each_operand(const Instr& in, F&& f) const {
    if (in.op == "call") {
      for (size_t k = 1; k < in.ops.size(); ++k) {
        unsigned char w = k < in.writes.size() ? in.writes[k] : 0;
        f(k, w != 0, w == 1);
      }
      return;
    }
    auto it = roles().find(in.op);
    if (it == roles().end()) return;
    const std::string& r = it->second;
    for (size_t k = 0; k < in.ops.size() && k < r.size(); ++k)
      if (r[k] != '-') f(k, r[k] != 'r', true);
  }

  bool value_varying(const Instr& in) const {
    bool vy = in.varying_result;
    each_operand(in, [&](size_t k, bool written, bool) {
      if (!written && in.ops[k].kind == Operand::Sym && varying(in.ops[k].value)) vy = true;
    });
    return vy;
  }

  bool sweep() {
    bool changed = false;
    const auto& code = prog_.code;
    for (size_t pc = 0; pc < code.size(); ++pc) {
      const Instr& in = code[pc];
      if (in.op == "if" || in.op == "loop") continue;
      bool vy = value_varying(in);
      bool ctx = eff_[static_cast<size_t>(inner_[pc])];
      each_operand(in, [&](size_t k, bool written, bool dep) {
        if (!written || in.ops[k].kind != Operand::Sym) return;
        int s = in.ops[k].value;
        if (!sym_ok(s) || vary_[static_cast<size_t>(s)] || !info_.inferred[static_cast<size_t>(s)]) return;
        if ((dep && vy) || (ctx && info_.control[static_cast<size_t>(s)])) {
          vary_[static_cast<size_t>(s)] = 1;
          changed = true;
        }
      });
    }
    return changed;
  }

  // Is the mask at pc partial relative to the scope that begins at decl_pc?
  bool partial_since(size_t pc, int decl_pc) const {
    int stop = decl_pc < 0 ? 0 : inner_[static_cast<size_t>(std::min<size_t>(static_cast<size_t>(decl_pc), prog_.code.size()))];
    for (int b = inner_[pc]; b >= 0 && b != stop; b = blocks_[static_cast<size_t>(b)].parent)
      if (partial(blocks_[static_cast<size_t>(b)])) return true;
    return false;
  }

  std::vector<StorageFinding> findings() const {
    std::vector<StorageFinding> out;
    const auto& code = prog_.code;
    for (size_t pc = 0; pc < code.size(); ++pc) {
      const Instr& in = code[pc];
      bool vy = value_varying(in);
      each_operand(in, [&](size_t k, bool written, bool dep) {
        if (!written || in.ops[k].kind != Operand::Sym) return;
        int s = in.ops[k].value;
        if (!sym_ok(s) || vary_[static_cast<size_t>(s)]) return;
        const Symbol& sy = prog_.syms[static_cast<size_t>(s)];
        if (sy.kind == SymKind::Temp || sy.kind == SymKind::Const) return;
        if (dep && vy) out.push_back({pc, s, true});
        else if (partial_since(pc, info_.decl_pc[static_cast<size_t>(s)])) out.push_back({pc, s, false});
      });
    }
    return out;
  }

  Program& prog_;
  const StorageInfo& info_;
  std::vector<Block> blocks_;
  std::vector<int> inner_;  // innermost block of each pc
  std::vector<size_t> jumps_;
  std::vector<unsigned char> vary_;
  std::vector<unsigned char> eff_;  // block runs with a partial mask (itself or an enclosing one)
};

}  // namespace

std::vector<StorageFinding> infer_storage(Program& prog, const StorageInfo& info) {
  return Pass(prog, info).run();
}

}  // namespace giles
