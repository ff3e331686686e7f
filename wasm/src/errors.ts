// pnp_status_t as a JavaScript error.

/** A failed call: `code` is pnp_status_name (the JSON error code, e.g. "not_finite"), `status`
 * the pnp_status_t number, and the message says what is wrong and where. */
export class PnpError extends Error {
  readonly code: string;
  readonly status: number;

  constructor(code: string, status: number, message: string) {
    super(message);
    this.name = "PnpError";
    this.code = code;
    this.status = status;
  }
}
