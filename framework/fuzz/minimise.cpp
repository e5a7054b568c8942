#include "framework/fuzz/minimise.h"

#include <functional>

#include "shaders/fuzz.h"

namespace ser::fuzz {

namespace {

uint32_t wordsOf(const Stmt& s) {
  switch (s.op) {
    case Op::Trace: return 1;
    case Op::Get: return getterWords(s.getter);
    case Op::Execute:
    case Op::ReorderExecute:
    case Op::TraceReorderExecute: return kFuzzPayloadWords;
    default: return 0;
  }
}

// New positions for the statements of one iteration space, walking the old tree and the new in lockstep;
// `copies` collects (old absolute slot, new absolute slot) pairs once the loops' new sizes are known.
struct Renumberer {
  const Program& old;
  Program& out;

  struct Space {
    const Stmt* oldLoop = nullptr;  // the loop this space iterates, as it was
    Stmt* newLoop = nullptr;
  };

  void assign(std::vector<Stmt>& body, uint32_t& rays, uint32_t& words) {
    for (Stmt& s : body) {
      if (usesRay(s.op)) s.ray = rays++;
      if (const uint32_t w = wordsOf(s)) {
        s.word = words;
        words += w;
      }
      if (s.op == Op::If) {
        assign(s.body, rays, words);
        assign(s.orElse, rays, words);
      }
      if (s.op == Op::Loop) {
        s.bodyRays = s.bodyWords = 0;
        assign(s.body, s.bodyRays, s.bodyWords);
        s.ray = rays;
        s.word = words;
        rays += s.count * s.bodyRays;
        words += s.count * s.bodyWords;
      }
    }
  }

  void copy(const std::vector<Stmt>& before, const std::vector<Stmt>& after, const Space& sp) {
    for (size_t i = 0; i < before.size(); ++i) {
      const Stmt& o = before[i];
      const Stmt& n = after[i];
      if (usesRay(o.op)) {
        const uint32_t iterations = sp.newLoop ? sp.newLoop->count : 1;
        for (uint32_t it = 0; it < iterations; ++it) {
          const uint32_t from = sp.oldLoop ? sp.oldLoop->ray + o.ray + it * sp.oldLoop->bodyRays : o.ray;
          const uint32_t to = sp.newLoop ? sp.newLoop->ray + n.ray + it * sp.newLoop->bodyRays : n.ray;
          for (uint32_t lane = 0; lane < kFuzzLanes; ++lane) {
            const size_t a = size_t(lane) * std::max(out.raysPerLane, 1u) + to, b = size_t(lane) * std::max(old.raysPerLane, 1u) + from;
            out.rays[a] = old.rays[b];
            out.hits[a] = old.hits[b];
          }
        }
      }
      if (o.op == Op::If) {
        copy(o.body, n.body, sp);
        copy(o.orElse, n.orElse, sp);
      }
      if (o.op == Op::Loop) copy(o.body, n.body, {&o, const_cast<Stmt*>(&n)});
    }
  }
};

// Calls edit(statement list, index) for every statement of the tree, depth first, before its children.
void forEachSite(std::vector<Stmt>& body, const std::function<void(std::vector<Stmt>&, size_t)>& edit) {
  for (size_t i = 0; i < body.size(); ++i) {
    edit(body, i);
    forEachSite(body[i].body, edit);
    forEachSite(body[i].orElse, edit);
  }
}

// The n-th site of a copy of p, edited by f; false when f declines (nothing to simplify there).
bool editSite(Program& p, size_t n, const std::function<bool(std::vector<Stmt>&, size_t)>& f) {
  size_t k = 0;
  bool done = false, applied = false;
  forEachSite(p.body, [&](std::vector<Stmt>& list, size_t i) {
    if (done || k++ != n) return;
    done = true;
    applied = f(list, i);
  });
  return applied;
}

// A loop body moved out into the enclosing space at iteration 0: its positions become the enclosing space's, and
// a loop-parity condition ((i0 + lane) & 1) == a, with i0 0, the lane condition it then is.
void hoist(std::vector<Stmt>& body, uint32_t rayBase, uint32_t wordBase) {
  for (Stmt& s : body) {
    s.ray += rayBase;
    s.word += wordBase;
    if (s.op == Op::If && s.cond == Cond::LoopParity) {
      s.cond = Cond::LaneMod;
      s.condB = s.condA;
      s.condA = 2;
    }
    hoist(s.body, rayBase, wordBase);
    hoist(s.orElse, rayBase, wordBase);
  }
}

}  // namespace

size_t statementCount(const std::vector<Stmt>& body) {
  size_t n = 0;
  for (const Stmt& s : body) n += 1 + statementCount(s.body) + statementCount(s.orElse);
  return n;
}

Program renumber(const Program& p) {
  Program out = p;
  out.raysPerLane = out.wordsPerLane = 0;
  Renumberer r{p, out};
  r.assign(out.body, out.raysPerLane, out.wordsPerLane);
  out.wordsPerLane = std::max(out.wordsPerLane, 1u);
  out.rays.assign(size_t(kFuzzLanes) * std::max(out.raysPerLane, 1u), Ray{});
  out.hits.assign(out.rays.size(), FuzzHitInput{});
  r.copy(p.body, out.body, {});
  return out;
}

std::vector<Program> candidates(const Program& p) {
  using Edit = std::function<bool(std::vector<Stmt>&, size_t)>;
  const std::vector<Edit> edits = {
      // Delete the statement.
      [](std::vector<Stmt>& l, size_t i) { l.erase(l.begin() + i); return true; },
      // An if becomes its taken or its other branch; a loop of one iteration, its body.
      [](std::vector<Stmt>& l, size_t i) {
        if (l[i].op != Op::If) return false;
        std::vector<Stmt> b = std::move(l[i].body);
        l.erase(l.begin() + i);
        l.insert(l.begin() + i, b.begin(), b.end());
        return true;
      },
      [](std::vector<Stmt>& l, size_t i) {
        if (l[i].op != Op::If || l[i].orElse.empty()) return false;
        std::vector<Stmt> b = std::move(l[i].orElse);
        l.erase(l.begin() + i);
        l.insert(l.begin() + i, b.begin(), b.end());
        return true;
      },
      [](std::vector<Stmt>& l, size_t i) {
        if (l[i].op != Op::Loop || l[i].count != 1 || l[i].divergentCount) return false;
        std::vector<Stmt> b = std::move(l[i].body);
        hoist(b, l[i].ray, l[i].word);
        l.erase(l.begin() + i);
        l.insert(l.begin() + i, b.begin(), b.end());
        return true;
      },
      // A loop cut to one iteration, the same for every lane.
      [](std::vector<Stmt>& l, size_t i) {
        if (l[i].op != Op::Loop || (l[i].count == 1 && !l[i].divergentCount)) return false;
        l[i].count = 1;
        l[i].divergentCount = false;
        return true;
      },
      // A hint made a constant 0 of no bits; a reorder by object made one by hint.
      [](std::vector<Stmt>& l, size_t i) {
        Stmt& s = l[i];
        const bool hinted = s.op == Op::Reorder || ((s.op == Op::ReorderExecute || s.op == Op::TraceReorderExecute) &&
                                                    s.reorder == ReorderForm::Hinted);
        if (!hinted || (s.hint == HintExpr::Constant && s.hintValue == 0 && s.bits == 0)) return false;
        s.hint = HintExpr::Constant;
        s.hintValue = 0;
        s.bits = 0;
        return true;
      },
      [](std::vector<Stmt>& l, size_t i) {
        Stmt& s = l[i];
        if ((s.op != Op::ReorderExecute && s.op != Op::TraceReorderExecute) || s.reorder != ReorderForm::Hinted) return false;
        s.reorder = ReorderForm::None;
        return true;
      },
  };
  std::vector<Program> out;
  const size_t sites = statementCount(p.body);
  for (const Edit& edit : edits)
    for (size_t n = 0; n < sites; ++n) {
      Program c = p;
      if (editSite(c, n, edit)) out.push_back(renumber(c));
    }
  return out;
}

Program minimise(const Program& failing, const StillFails& stillFails, MinimiseStats* stats) {
  Program p = failing;
  MinimiseStats st;
  st.statementsBefore = statementCount(p.body);
  for (;;) {
    const std::vector<Program> c = candidates(p);
    if (c.empty()) break;
    const std::vector<bool> fails = stillFails(c);
    ++st.rounds;
    st.candidates += c.size();
    size_t k = 0;
    while (k < c.size() && !(k < fails.size() && fails[k])) ++k;
    if (k == c.size()) break;
    p = c[k];
  }
  st.statementsAfter = statementCount(p.body);
  if (stats) *stats = st;
  return p;
}

}  // namespace ser::fuzz
