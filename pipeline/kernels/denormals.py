"""llvmpipe's floating-point environment: it draws with denormals flushed to zero, inputs and results alike
(draw_pt.c draw_vbo and lp_rast.c's threads call util_fpstate_set_denorms_to_zero: MXCSR's DAZ and FTZ bits on
x86), so `x * 2.0` of a denormal x is 0 there, in the vertex and the fragment stage (measured). The stage loops
do the same: each sets the bits for the thread running it, and puts them back before it returns. In debug mode
the loops run as Python and set them for the interpreter's thread, where numpy's float32 arithmetic obeys them
too; `flushed_denormals()` restores them whatever happens.

On a processor that is not x86 these change nothing (llvmpipe sets that architecture's own bits; not
emulated)."""
import contextlib
import platform

from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic, overload

X86 = platform.machine().lower() in ("x86_64", "amd64", "i386", "i686")
_DAZ_FTZ = 0x8040              # MXCSR bit 6 (denormals are zero) and bit 15 (flush to zero)


def _mxcsr_call(builder, name, slot):
    function = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.VoidType(), [ir.IntType(8).as_pointer()]),
                                              f"llvm.x86.sse.{name}")
    builder.call(function, [builder.bitcast(slot, ir.IntType(8).as_pointer())])


def _changed_mxcsr(builder, change):
    """Loads MXCSR changed by change(builder, before); returns the value before."""
    if not X86:
        return ir.Constant(ir.IntType(32), 0)
    slot = cgutils.alloca_once(builder, ir.IntType(32))
    _mxcsr_call(builder, "stmxcsr", slot)
    before = builder.load(slot)
    builder.store(change(builder, before), slot)
    _mxcsr_call(builder, "ldmxcsr", slot)
    return before


@intrinsic
def _set_daz_ftz(typingctx):
    """Sets DAZ and FTZ; returns the MXCSR before."""
    def codegen(context, builder, signature, arguments):
        return _changed_mxcsr(builder, lambda b, before: b.or_(before, ir.Constant(ir.IntType(32), _DAZ_FTZ)))
    return types.uint32(), codegen


@intrinsic
def _clear_daz_ftz(typingctx):
    """Clears DAZ and FTZ; returns the MXCSR before."""
    def codegen(context, builder, signature, arguments):
        return _changed_mxcsr(builder, lambda b, before: b.and_(before, ir.Constant(ir.IntType(32),
                                                                                   ~_DAZ_FTZ & 0xFFFFFFFF)))
    return types.uint32(), codegen


@intrinsic
def _set_mxcsr(typingctx, value):
    def codegen(context, builder, signature, arguments):
        if X86:
            slot = cgutils.alloca_once(builder, ir.IntType(32))
            builder.store(arguments[0], slot)
            _mxcsr_call(builder, "ldmxcsr", slot)
        return context.get_dummy_value()
    return types.void(types.uint32), codegen


@njit(cache=True)
def _flush_now():
    return _set_daz_ftz()


@njit(cache=True)
def _restore_now(state):
    _set_mxcsr(state)


def flush_denormals():
    """Flush denormals to zero in this thread, as llvmpipe draws; returns the state to restore."""
    return _flush_now()


def restore_fp_state(state):
    _restore_now(state)


@njit(cache=True)
def _keep_now():
    return _clear_daz_ftz()


def keep_denormals():
    """Denormals kept (IEEE arithmetic) in this thread, as llvmpipe blends half-float targets
    (lp_state_fs.c:2458-2461); returns the state to restore."""
    return _keep_now()


@overload(keep_denormals)
def _keep_denormals():
    return lambda: _clear_daz_ftz()


@overload(flush_denormals)
def _flush_denormals():
    return lambda: _set_daz_ftz()


@overload(restore_fp_state)
def _restore_fp_state(state):
    return lambda state: _set_mxcsr(state)


@contextlib.contextmanager
def flushed_denormals():
    """Denormals flushed in this thread for the block, the state before restored after it, even on an error."""
    state = flush_denormals()
    try:
        yield
    finally:
        restore_fp_state(state)
