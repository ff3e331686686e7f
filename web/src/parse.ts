// The import box: JSON in the interchange format, or CSV with columns X,Y,Z,u,v (or X,Y,Z,bx,by,bz),
// header optional. CSV cells are kept as typed, so a bad one is marked in the table, not refused.
import { PROBLEM_FIELDS, type Problem } from "pnpkit";
import { columnsOf, draftOf, emptyRow, parseNumber, type Draft, type InputMode } from "./draft";

/** What the pasted text describes; `current` supplies the intrinsics and options CSV has no room for. */
export function parseImport(text: string, current: Draft): Draft {
  const s = text.trim();
  if (s === "") throw new Error("the import box is empty");
  if (s.startsWith("{")) return draftOf(parseProblem(s));
  return parseCsv(s, current);
}

/** One JSON object; of JSON Lines, the first line. */
function parseProblem(text: string): Problem {
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (whole) {
    try {
      value = JSON.parse(text.split("\n")[0]);
    } catch {
      throw new Error(`not valid JSON: ${(whole as Error).message}`);
    }
  }
  if (typeof value !== "object" || value === null || Array.isArray(value)) throw new Error("the JSON must be one problem object");
  // A misspelt field ("tolerence") would otherwise be dropped without a word.
  const unknown = Object.keys(value).filter((k) => !PROBLEM_FIELDS.has(k));
  if (unknown.length) throw new Error(`unknown field${unknown.length > 1 ? "s" : ""} ${unknown.map((k) => `"${k}"`).join(", ")}`);
  return value as Problem;
}

const split = (line: string): string[] => line.trim().split(/\s*[,;\t]\s*|\s+/);

function parseCsv(text: string, current: Draft): Draft {
  const lines = text.split(/\r?\n/).filter((l) => l.trim() !== "");
  const first = split(lines[0]);
  const header = first.some((cell) => typeof parseNumber(cell) === "string" && /^[a-z_]+$/i.test(cell.trim()));
  const body = (header ? lines.slice(1) : lines).map(split);
  const width = header ? first.length : body[0]?.length ?? 0;
  const mode: InputMode = width >= 6 ? "bearings" : current.mode === "bearings" ? "pixels" : current.mode;
  const names = columnsOf(mode);
  // With a header, columns are found by name (any order); without, they are taken in order.
  const order = header ? names.map((name) => first.findIndex((h) => h.trim().toLowerCase() === name.toLowerCase())) : names.map((_, k) => k);
  const missing = names.filter((_, k) => order[k] < 0);
  if (missing.length) throw new Error(`the CSV header lacks ${missing.join(", ")} (expected ${names.join(",")})`);
  if (!body.length) throw new Error("the CSV has no rows");
  const rows = body.map((cells) => {
    const row = emptyRow();
    order.forEach((from, k) => (row[k] = cells[from] ?? ""));
    return row;
  });
  return { ...current, mode, rows };
}
