"""A memory prefetch hint for the compiled kernels (LLVM's ``llvm.prefetch``)."""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def prefetch(typingctx, arr, i, k):  # pragma: no cover - compiled
    """Ask the processor to bring ``arr[i, k]`` of a 2-D array into cache, for reading.

    A hint, not a load: it changes no value, and an address outside the array does not
    fault (no bounds are checked). The walk uses it to start fetching the weight rows of the
    nodes it may step to next while it is still choosing where to step now: on large maps
    the tables do not stay in cache, and the walk otherwise waits for memory at each step.
    """
    sig = types.void(arr, i, k)

    def codegen(context, builder, signature, args):
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        ptr = cgutils.get_item_pointer(
            context, builder, aryty, ary, [args[1], args[2]], wraparound=False
        )
        i8p = ir.IntType(8).as_pointer()
        i32 = ir.IntType(32)
        fn = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32]), "llvm.prefetch.p0"
        )
        # read (0), high temporal locality (3), data cache (1)
        builder.call(fn, [builder.bitcast(ptr, i8p), i32(0), i32(3), i32(1)])
        return context.get_dummy_value()

    return sig, codegen
