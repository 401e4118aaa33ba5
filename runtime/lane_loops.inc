// The lane loops, included once per instruction set by vm_internal.h inside a namespace of its own
// and a region compiled for that set (no include guard, no includes: the namespace and the
// pragmas come from the includer). The loops are the same source for every set; the compiler
// vectorises them, and each per-lane function F is inlined into them from rsl_math.h, compiled
// there with the set's instructions. F is the one scalar definition the library, constant folding
// and the native baselines call too, so every set computes the same bits (IEEE rounds each
// operation alike at any width; -ffp-contract=off keeps multiplies and adds apart).

/// Kernels for a pure function F applied lane by lane: operand 0 is the result, operands 1..k the
/// arguments. One instantiation per pattern of uniform/varying arguments, so uniform operands are
/// read as scalars inside the loop; a uniform result is computed once.
template <auto F, class Sig = decltype(F)> struct Lanes;

template <auto F, class R, class... A> struct Lanes<F, R (*)(A...)> {
    static constexpr size_t K = sizeof...(A);
    using Result = std::decay_t<R>;

    // Flattened: F and everything it calls are inlined here whatever the unit's inlining budget
    // (kernels.cpp is large enough that GCC otherwise stops inlining the bigger functions, pow's and
    // atan2's double-precision bodies, and a call in the loop keeps it scalar).
    template <unsigned VMask, size_t... I>
    [[gnu::flatten]] static void varying(Exec& x, const PInstr& in, std::index_sequence<I...>) {
        float* d = in.p[0];
        const int n = x.n;
        if (x.full) {
            for (int i = 0; i < n; ++i)
                Lane<Result>::store(d, i, F(Lane<std::decay_t<A>>::template load<((VMask >> I) & 1) != 0>(in.p[I + 1], i)...));
        } else {
            const uint8_t* m = x.mask;
            for (int i = 0; i < n; ++i)
                Lane<Result>::store_masked(
                    d, i, F(Lane<std::decay_t<A>>::template load<((VMask >> I) & 1) != 0>(in.p[I + 1], i)...), m[i]);
        }
    }
    template <unsigned VMask> static void varying_kernel(Exec& x, const PInstr& in) {
        varying<VMask>(x, in, std::index_sequence_for<A...>{});
    }
    template <size_t... I> static void uniform(const PInstr& in, std::index_sequence<I...>) {
        store_uniform<Result>(in.p[0], F(Lane<std::decay_t<A>>::template load<false>(in.p[I + 1], 0)...));
    }
    static void uniform_kernel(Exec&, const PInstr& in) { uniform(in, std::index_sequence_for<A...>{}); }

    template <unsigned... M> static constexpr std::array<Kernel, sizeof...(M)> table(std::integer_sequence<unsigned, M...>) {
        return {&varying_kernel<M>...};
    }
    /// The kernel for these operands (in.varying[0] is the result's uniformity).
    static Kernel select(const PInstr& in) {
        if (!in.varying[0]) return &uniform_kernel;
        static constexpr auto kTable = table(std::make_integer_sequence<unsigned, (1u << K)>{});
        unsigned mask = 0;
        // Written without the member K: GCC 12 miscompiles `i < K` here under -fsanitize=undefined.
        for (unsigned i = 0; i < static_cast<unsigned>(sizeof...(A)); ++i)
            if (in.varying[i + 1]) mask |= 1u << i;
        return kTable[mask];
    }
};

template <auto F, class R, class... A> struct Lanes<F, R (*)(A...) noexcept> : Lanes<F, R (*)(A...)> {};

