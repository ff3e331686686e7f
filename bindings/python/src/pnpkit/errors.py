"""pnp_status_t as Python exceptions: one class per code, all of them PnpError."""
from . import _abi


class PnpError(ValueError):
    """A call that failed: .code is pnp_status_name (the JSON error code, e.g. "not_finite"), .status
    the pnp_status_t number, and the message says what is wrong and where."""

    def __init__(self, code, status, message):
        super().__init__(message)
        self.code = code
        self.status = status
        self.message = message

    def __repr__(self):
        return f"{type(self).__name__}(code={self.code!r}, status={self.status}, message={self.message!r})"


class NullPointer(PnpError): pass
class InvalidCount(PnpError): pass
class NotFinite(PnpError): pass
class InvalidIntrinsics(PnpError): pass
class InvalidTolerance(PnpError): pass
class CoincidentPoints(PnpError): pass
class CoincidentRays(PnpError): pass
class BufferTooSmall(PnpError): pass
class InvalidInput(PnpError): pass
class ParseError(PnpError): pass
class DegenerateConfiguration(PnpError): pass
class InternalError(PnpError): pass


# By pnp_status_t value; tests/test_errors.py holds each class to pnp_status_name.
ERRORS = {
    _abi.PNP_ERR_NULL_POINTER: NullPointer,
    _abi.PNP_ERR_INVALID_COUNT: InvalidCount,
    _abi.PNP_ERR_NOT_FINITE: NotFinite,
    _abi.PNP_ERR_INVALID_INTRINSICS: InvalidIntrinsics,
    _abi.PNP_ERR_INVALID_TOLERANCE: InvalidTolerance,
    _abi.PNP_ERR_COINCIDENT_POINTS: CoincidentPoints,
    _abi.PNP_ERR_COINCIDENT_RAYS: CoincidentRays,
    _abi.PNP_ERR_BUFFER_TOO_SMALL: BufferTooSmall,
    _abi.PNP_ERR_INVALID_INPUT: InvalidInput,
    _abi.PNP_ERR_PARSE: ParseError,
    _abi.PNP_ERR_DEGENERATE_CONFIGURATION: DegenerateConfiguration,
    _abi.PNP_ERR_INTERNAL: InternalError,
}


def error(lib, status, message):
    """The exception of a failed status, with the C library's name for it."""
    code = lib.pnp_status_name(status).decode()
    return ERRORS.get(status, PnpError)(code, status, message)
