// The interpreter: binds a Program's symbols to storage, then runs its code over the grid.
// Data flow per instruction: the frame stack gives the running mask; plain ops call the typed
// kernel the loader chose (one indirect call per instruction per grid); control ops push/pop
// frames (docs/bytecode.md "Masks"): if/else, loops, break/continue N, inlined functions and
// return, illuminance over lights, illuminate/solar in light shaders. A block whose mask has no
// active point is skipped. The loop is resumable: a debug hook may pause before any instruction.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "exec.h"
#include "lighting.h"

namespace slander::detail {

float* Exec::scratch(int slot, int floats) {
  if (static_cast<int>(scratch_bufs.size()) <= slot) {
    scratch_bufs.resize(slot + 1);
    scratch_sizes.resize(slot + 1, 0);
  }
  if (scratch_sizes[slot] < floats) {
    scratch_bufs[slot] = make_aligned_floats(floats);
    scratch_sizes[slot] = floats;
  }
  return scratch_bufs[slot].get();
}

void Exec::error(const std::string& message) {
  Diagnostic dg;
  dg.severity = Severity::Error;
  dg.message = message;
  if (prog && pc >= 0 && pc < static_cast<int>(prog->code().size())) {
    CodeLocation loc = prog->location(pc);
    if (loc.file >= 0) dg.loc.file = intern_file_name(prog->files()[loc.file]);
    dg.loc.line = loc.line;
    dg.loc.col = loc.col;
  }
  errors.push_back(dg);
  failed = true;
}

void Exec::count_faults(int s, int comps) {
  if (s < 0 || s >= static_cast<int>(faults.size())) return;
  int cnt = v(s) ? n : 1;
  float* base = data[s];
  int step = cstep[s];
  SymFaults& f = faults[s];
  for (int c = 0; c < comps; ++c) {
    float* p = base + c * step;
    for (int i = 0; i < cnt; ++i) {
      if (cnt > 1 && !active(i)) continue;
      float val = p[i];
      if (std::isnan(val)) {
        ++f.nan;
        p[i] = 0.0f;
      } else if (std::isinf(val)) {
        ++f.inf;
      }
    }
  }
}

void exec_bind_storage(Exec& x, const Program& prog, int npoints, int stride, int nu, int nv) {
  x.prog = &prog;
  x.n = npoints;
  x.stride = stride;
  if (stride != x.mask_buffer_stride) {  // a larger grid must not reuse smaller mask buffers
    x.mask_buffers.clear();
    x.mask_buffer_stride = stride;
  }
  x.nu = nu;
  x.nv = nv;
  const auto& syms = prog.symbols();
  std::size_t ns = syms.size();
  x.data.assign(ns, nullptr);
  x.cstep.assign(ns, 1);
  x.vary.assign(ns, 0);
  x.str.resize(ns);
  for (auto& v : x.str) v.clear();
  x.faults.assign(ns, SymFaults{});
  std::vector<std::size_t>& off = x.offsets;
  off.assign(ns, 0);
  std::size_t total = 0;
  for (std::size_t s = 0; s < ns; ++s) {
    const Symbol& sy = syms[s];
    x.vary[s] = sy.varying;
    x.cstep[s] = sy.varying ? stride : 1;
    if (sy.kind == SymKind::Global || sy.type.base == BaseType::String) continue;
    std::size_t nf = static_cast<std::size_t>(sy.type.ncomp()) * sy.type.elements() *
                     (sy.varying ? stride : 1);
    off[s] = total;
    total += (nf + 15) / 16 * 16;
  }
  if (total > x.arena_size || !x.arena) {
    x.arena = make_aligned_floats(total);
    x.arena_size = total;
  }
  for (std::size_t s = 0; s < ns; ++s) {
    const Symbol& sy = syms[s];
    if (sy.kind == SymKind::Global) continue;
    int cnt = sy.varying ? npoints : 1;
    if (sy.type.base == BaseType::String) {
      x.str[s].assign(static_cast<std::size_t>(sy.type.elements()) * cnt, std::string());
      for (int e = 0; e < sy.type.elements() && e < static_cast<int>(sy.strings.size()); ++e)
        for (int i = 0; i < cnt; ++i) x.str[s][e * cnt + i] = sy.strings[e];
      continue;
    }
    float* p = x.arena.get() + off[s];
    x.data[s] = p;
    int comps = sy.type.ncomp() * sy.type.elements();
    if (sy.values.empty() && sy.varying) {  // zeros (most locals and temporaries): one memset
      std::memset(p, 0, sizeof(float) * static_cast<std::size_t>(comps) * x.cstep[s]);
      continue;
    }
    for (int c = 0; c < comps; ++c) {
      float val = c < static_cast<int>(sy.values.size()) ? sy.values[c] : 0.0f;
      float* q = p + static_cast<std::size_t>(c) * x.cstep[s];
      for (int i = 0; i < cnt; ++i) q[i] = val;
    }
  }
  if (x.mask_buffer_stride != stride) {  // a bigger grid than the buffers were made for
    x.mask_buffers.clear();
    x.mask_buffer_stride = stride;
  }
  x.full_mask.assign(stride, 0);
  std::fill(x.full_mask.begin(), x.full_mask.begin() + npoints, 1);
  x.lit.assign(stride, 0);
  x.illuminated = false;
  x.executed = 0;
  x.done = false;
  x.failed = false;
  x.out_of_budget = false;
  x.errors.clear();
  x.random_counter = 0;
}

namespace {

std::uint8_t* buffer(Exec& x, int depth, int which) {
  std::size_t need = static_cast<std::size_t>(depth) * 3 + which + 1;
  while (x.mask_buffers.size() < need)
    x.mask_buffers.push_back(std::make_unique<std::uint8_t[]>(x.stride));
  return x.mask_buffers[depth * 3 + which].get();
}

int count(const Exec& x, const std::uint8_t* m) {
  int c = 0;
  for (int i = 0; i < x.n; ++i) c += m[i];
  return c;
}

void set_current(Exec& x) {
  const Frame& f = x.frames.back();
  x.mask = f.mask;
  int c = count(x, f.mask);
  x.all_on = c == x.n;
  x.any_on = c > 0;
}

Frame& push(Exec& x, FrameKind kind, int op_pc, int end) {
  Frame f;
  f.kind = kind;
  f.op_pc = op_pc;
  f.end = end;
  f.depth = static_cast<int>(x.frames.size());
  x.frames.push_back(f);
  return x.frames.back();
}

void pop(Exec& x, int new_pc) {
  x.frames.pop_back();
  x.pc = new_pc;
  set_current(x);
}

// Condition of point i (c is a float symbol).
inline bool cond_at(const Exec& x, int c, int i) { return x.data[c][x.v(c) ? i : 0] != 0.0f; }

bool is_loop(FrameKind k) {
  return k == FrameKind::LoopCond || k == FrameKind::LoopBody || k == FrameKind::LoopStep ||
         k == FrameKind::Illuminance;
}

void clear_points(Exec& x, std::uint8_t* m, const std::uint8_t* gone) {
  if (!m) return;
  for (int i = 0; i < x.n; ++i) m[i] &= static_cast<std::uint8_t>(!gone[i]);
}

// break / continue / return: remove the active points from the frames up to the target.
enum class JumpKind { Break, Continue, Return };
void jump(Exec& x, JumpKind kind, int levels) {
  std::uint8_t* gone = reinterpret_cast<std::uint8_t*>(x.scratch(kScratchJumpMask, x.stride / 4 + 16));
  std::memcpy(gone, x.mask, x.n);
  for (int k = static_cast<int>(x.frames.size()) - 1; k >= 1; --k) {
    Frame& f = x.frames[k];
    clear_points(x, f.mask, gone);
    bool target = false;
    if (kind == JumpKind::Return) {
      target = f.kind == FrameKind::Func;
      if (is_loop(f.kind)) clear_points(x, f.run, gone);  // no further iterations either
    } else if (is_loop(f.kind)) {
      target = --levels == 0;
      // A loop the jump leaves (break, or any loop inside the target) loses the points for
      // its next iterations too; continue keeps them in its own loop.
      if (!(target && kind == JumpKind::Continue)) clear_points(x, f.run, gone);
    }
    if (!target && f.kind == FrameKind::IfThen) clear_points(x, f.alt, gone);
    if (target) break;
  }
  x.pc = x.frames.back().end;  // the current block has no active point left
  set_current(x);
}

void do_if(Exec& x, const Instruction& in) {
  int c = in.args[0], e = in.args[1], d = in.args[2];
  Frame& parent = x.frames.back();
  std::uint8_t* pm = parent.mask;
  if (!x.v(c)) {
    if (cond_at(x, c, 0)) {
      Frame& f = push(x, FrameKind::IfThen, x.pc, e);
      f.mask = pm;
      f.light = 1;  // uniform marker
      x.pc = x.pc + 1;
    } else if (e < d) {
      Frame& f = push(x, FrameKind::IfElse, x.pc, d);
      f.mask = pm;
      x.pc = e;
    } else {
      x.pc = d;
    }
    return;  // mask unchanged
  }
  int depth = static_cast<int>(x.frames.size());
  std::uint8_t* tm = buffer(x, depth, 0);
  std::uint8_t* em = buffer(x, depth, 1);
  const float* cv = x.data[c];
  int nt = 0, ne = 0;
  for (int i = 0; i < x.n; ++i) {
    std::uint8_t on = pm[i];
    std::uint8_t t = on & static_cast<std::uint8_t>(cv[i] != 0.0f);
    tm[i] = t;
    em[i] = on & static_cast<std::uint8_t>(!t);
    nt += t;
    ne += em[i];
  }
  if (nt > 0) {
    Frame& f = push(x, FrameKind::IfThen, x.pc, e);
    f.mask = tm;
    f.alt = ne > 0 && e < d ? em : nullptr;
    x.pc = x.pc + 1;
  } else if (ne > 0 && e < d) {
    Frame& f = push(x, FrameKind::IfElse, x.pc, d);
    f.mask = em;
    x.pc = e;
  } else {
    x.pc = d;
    return;
  }
  set_current(x);
}

void do_loop(Exec& x, const Instruction& in) {
  int b = in.args[1];
  int depth = static_cast<int>(x.frames.size());
  std::uint8_t* pm = x.frames.back().mask;
  std::uint8_t* r = buffer(x, depth, 0);
  std::memcpy(r, pm, x.stride);
  Frame& f = push(x, FrameKind::LoopCond, x.pc, b);
  f.run = r;
  f.mask = r;
  f.alt = buffer(x, depth, 1);
  x.pc = x.pc + 1;
  set_current(x);
}

void do_fnenter(Exec& x, const Instruction& in) {
  int depth = static_cast<int>(x.frames.size());
  std::uint8_t* pm = x.frames.back().mask;
  std::uint8_t* m = buffer(x, depth, 0);
  std::memcpy(m, pm, x.stride);
  Frame& f = push(x, FrameKind::Func, x.pc, in.args[0]);
  f.mask = m;
  x.pc = x.pc + 1;
  set_current(x);
}

void do_lighting(Exec& x, const Instruction& in) {
  int depth = static_cast<int>(x.frames.size());
  std::uint8_t* pm = x.frames.back().mask;
  int end = in.args.back();
  if (in.op == Op::op_illuminance || in.op == Op::op_illuminance_cone ||
      in.op == Op::op_illuminance_cat || in.op == Op::op_illuminance_cat_cone) {
    std::uint8_t* r = buffer(x, depth, 0);
    std::memcpy(r, pm, x.stride);
    Frame& f = push(x, FrameKind::Illuminance, x.pc, end);
    f.run = r;
    f.mask = buffer(x, depth, 1);
    f.light = -1;
    std::memset(f.mask, 0, x.stride);
    if (illuminance_next(x, f)) {
      x.pc = f.op_pc + 1;
      set_current(x);
    } else {
      pop(x, end);
    }
    return;
  }
  // illuminate / solar (light shaders)
  std::uint8_t* m = buffer(x, depth, 0);
  std::memcpy(m, pm, x.stride);
  Frame& f = push(x, FrameKind::LightBody, x.pc, end);
  f.mask = m;
  light_body_begin(x, f, in);
  if (count(x, m) > 0) {
    x.pc = f.op_pc + 1;
    set_current(x);
  } else {
    pop(x, end);
  }
}

void end_block(Exec& x) {
  Frame& f = x.frames.back();
  const auto& code = x.prog->code();
  switch (f.kind) {
    case FrameKind::Root:
      x.done = true;
      return;
    case FrameKind::IfThen: {
      const Instruction& in = code[f.op_pc];
      int e = in.args[1], d = in.args[2];
      if (f.light != 1 && f.alt && count(x, f.alt) > 0) {
        f.kind = FrameKind::IfElse;
        f.mask = f.alt;
        f.alt = nullptr;
        f.end = d;
        x.pc = e;
        set_current(x);
      } else {
        pop(x, d);
      }
      return;
    }
    case FrameKind::IfElse:
      pop(x, code[f.op_pc].args[2]);
      return;
    case FrameKind::LoopCond: {
      const Instruction& in = code[f.op_pc];
      int c = in.args[0], b = in.args[1], d = in.args[3];
      int alive = 0;
      if (!x.v(c)) {
        if (!cond_at(x, c, 0)) std::memset(f.run, 0, x.stride);
        alive = count(x, f.run);
      } else {
        const float* cv = x.data[c];
        for (int i = 0; i < x.n; ++i) {
          f.run[i] &= static_cast<std::uint8_t>(cv[i] != 0.0f);
          alive += f.run[i];
        }
      }
      if (alive == 0) {
        pop(x, d);
        return;
      }
      std::memcpy(f.alt, f.run, x.stride);
      f.kind = FrameKind::LoopBody;
      f.mask = f.alt;
      f.end = in.args[2];
      x.pc = b;
      set_current(x);
      return;
    }
    case FrameKind::LoopBody: {
      const Instruction& in = code[f.op_pc];
      if (count(x, f.run) == 0) {
        pop(x, in.args[3]);
        return;
      }
      f.kind = FrameKind::LoopStep;
      f.mask = f.run;
      f.end = in.args[3];
      x.pc = in.args[2];
      set_current(x);
      return;
    }
    case FrameKind::LoopStep: {
      const Instruction& in = code[f.op_pc];
      ++x.executed;  // the back edge counts, so even an empty loop meets the budget
      if (count(x, f.run) == 0) {
        pop(x, in.args[3]);
        return;
      }
      f.kind = FrameKind::LoopCond;
      f.mask = f.run;
      f.end = in.args[1];
      x.pc = f.op_pc + 1;
      set_current(x);
      return;
    }
    case FrameKind::Func:
      pop(x, f.end);  // the fnexit instruction runs next
      return;
    case FrameKind::Illuminance: {
      int end = f.end;
      if (count(x, f.run) > 0 && illuminance_next(x, f)) {
        x.pc = f.op_pc + 1;
        set_current(x);
      } else {
        pop(x, end);
      }
      return;
    }
    case FrameKind::LightBody:
      pop(x, f.end);
      return;
  }
}

}  // namespace

void exec_start_masked(Exec& x, int begin, int end, const std::uint8_t* m) {
  x.frames.clear();
  std::uint8_t* root = buffer(x, 0, 0);
  std::memcpy(root, m, x.stride);
  Frame& f = push(x, FrameKind::Root, -1, end);
  f.mask = root;
  x.pc = begin;
  x.section_end = end;
  x.done = false;
  set_current(x);
}

void exec_start(Exec& x, int begin, int end) { exec_start_masked(x, begin, end, x.full_mask.data()); }

RunResult exec_run(Exec& x, DebugHook* hook) {
  const auto& code = x.prog->code();
  while (!x.done) {
    if (x.pc >= x.frames.back().end) {
      if (hook && x.frames.back().kind == FrameKind::Illuminance && hook->before_block_end(x)) return RunResult::Paused;
      end_block(x);
      if (x.budget && x.executed > x.budget) {
        x.error("instruction budget of " + std::to_string(x.budget) + " exceeded (runaway loop?)");
        x.out_of_budget = true;
        return RunResult::Error;
      }
      continue;
    }
    // A block whose points all left (break/continue/return) runs no further instruction: even a
    // uniform one, which would otherwise run once for no point.
    if (!x.any_on) {
      x.pc = x.frames.back().end;
      continue;
    }
    if (hook && hook->before(x)) return RunResult::Paused;
    if (x.budget && x.executed >= x.budget) {
      x.error("instruction budget of " + std::to_string(x.budget) +
              " exceeded (runaway loop?)");
      x.out_of_budget = true;
      return RunResult::Error;
    }
    const Instruction& in = code[x.pc];
    ++x.executed;
    if (in.kernel) {
      in.kernel(x, in);
      if (x.failed) return RunResult::Error;
      ++x.pc;
      continue;
    }
    switch (in.op) {
      case Op::op_if: do_if(x, in); break;
      case Op::op_loop: do_loop(x, in); break;
      case Op::op_break: jump(x, JumpKind::Break, in.args[0]); break;
      case Op::op_continue: jump(x, JumpKind::Continue, in.args[0]); break;
      case Op::op_return: jump(x, JumpKind::Return, 0); break;
      case Op::op_fnenter: do_fnenter(x, in); break;
      case Op::op_illuminance: case Op::op_illuminance_cone: case Op::op_illuminance_cat:
      case Op::op_illuminance_cat_cone: case Op::op_illuminate: case Op::op_illuminate_cone:
      case Op::op_solar: case Op::op_solar_cone:
        do_lighting(x, in);
        break;
      default: ++x.pc; break;  // nop, fnexit
    }
    if (x.failed) return RunResult::Error;
  }
  return RunResult::Done;
}

int exec_fn_depth(const Exec& x) {
  int d = 0;
  for (const auto& f : x.frames) d += f.kind == FrameKind::Func;
  return d;
}

}  // namespace slander::detail
