// The execution mask's kernels (a varying if, its else and end, a loop's test and its continue
// point), included once per instruction set by vm.cpp through runtime/per_target.h, inside a
// namespace of its own and a region compiled for that set, so the mask loops run on whole vector
// registers. No include guard, no includes: push_frame, top and the types come from vm.cpp.
// Masks are bytes of 0 or 1, so `&`, `^ 1` and a sum are the lane logic and its count.

/// mask &= c != 0 lane by lane, the result also into `taken`; the lanes left on.
inline int and_condition(uint8_t* __restrict mask, uint8_t* __restrict taken, const float* __restrict c, int n) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
        const uint8_t on = mask[i] & static_cast<uint8_t>(c[i] != 0.0f);
        taken[i] = on;
        mask[i] = on;
        count += on;
    }
    return count;
}

/// mask &= c != 0 lane by lane; the lanes left on.
inline int and_condition(uint8_t* __restrict mask, const float* __restrict c, int n) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
        const uint8_t on = mask[i] & static_cast<uint8_t>(c[i] != 0.0f);
        mask[i] = on;
        count += on;
    }
    return count;
}

inline int count_lanes(const uint8_t* __restrict m, int n) {
    int count = 0;
    for (int i = 0; i < n; ++i) count += m[i];
    return count;
}

inline void set_count(Exec& x, int count) {
    x.count = count;
    x.full = count == x.n;
}

// IFV: the frame keeps the mask; the lanes whose condition holds run (and are kept in `extra` for
// ELSEV). A uniform condition keeps the whole mask or none of it, with no lane loop.
void k_ifv(Exec& x, const PInstr& in) {
    if (!push_frame(x, FrameKind::If)) return;
    Frame& f = x.frames.back();
    const float* c = in.p[0];
    if (in.varying[0]) {
        f.extra_count = and_condition(x.mask, f.extra.data(), c, x.n);
        set_count(x, f.extra_count);
    } else if (c[0] != 0.0f) {
        std::memcpy(f.extra.data(), x.mask, N);
        f.extra_count = x.count;
    } else {
        std::memset(f.extra.data(), 0, N);
        std::memset(x.mask, 0, N);
        f.extra_count = 0;
        set_count(x, 0);
    }
    if (x.count == 0) x.pc = in.raw[1];
}

// ELSEV: the lanes that were running at the if and did not take it.
void k_elsev(Exec& x, const PInstr& in) {
    Frame* f = top(x, FrameKind::If);
    if (!f) return;
    const uint8_t* __restrict saved = f->saved.data();
    const uint8_t* __restrict extra = f->extra.data();
    uint8_t* __restrict mask = x.mask;
    const int n = x.n;
    for (int i = 0; i < n; ++i) mask[i] = saved[i] & (extra[i] ^ 1);
    set_count(x, f->counted ? f->saved_count - f->extra_count : count_lanes(mask, n));
    if (x.count == 0) x.pc = in.raw[0];
}

// The end of an if, a loop or an inlined function: the mask at its start, and its count.
void pop_restore(Exec& x, FrameKind kind) {
    Frame* f = top(x, kind);
    if (!f) return;
    std::memcpy(x.mask, f->saved.data(), N);
    set_count(x, f->counted ? f->saved_count : count_lanes(x.mask, x.n));
    x.frames.pop_back();
}
void k_endifv(Exec& x, const PInstr&) { pop_restore(x, FrameKind::If); }
void k_endloopv(Exec& x, const PInstr&) { pop_restore(x, FrameKind::Loop); }
void k_endfuncv(Exec& x, const PInstr&) { pop_restore(x, FrameKind::Func); }

void k_looptest(Exec& x, const PInstr& in) {
    const float* c = in.p[0];
    if (in.varying[0]) {
        set_count(x, and_condition(x.mask, c, x.n));
    } else if (c[0] == 0.0f) {
        std::memset(x.mask, 0, N);
        set_count(x, 0);
    }
    if (x.count == 0) x.pc = in.raw[1];
}

// CONTPOINT: the lanes that continued in this loop run again.
void k_contpoint(Exec& x, const PInstr&) {
    Frame* f = top(x, FrameKind::Loop);
    if (!f) return;
    uint8_t* __restrict mask = x.mask;
    uint8_t* __restrict extra = f->extra.data();
    const int n = x.n;
    int count = 0;
    for (int i = 0; i < n; ++i) {
        mask[i] = mask[i] | extra[i];
        extra[i] = 0;
        count += mask[i];
    }
    set_count(x, count);
}
