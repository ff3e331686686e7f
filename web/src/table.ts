// The editable table of control points and image points: one text input per cell (so whatever is
// typed stays as typed), spreadsheet-style keys, add/remove rows, and messages at the cells they concern.
import { columnsOf, emptyRow, type InputMode, type Issue } from "./draft";
import { el } from "./dom";

/** Shows a message under an input and marks it invalid for assistive technology. */
export function markInput(input: HTMLInputElement, message: string, testid: string): void {
  input.setAttribute("aria-invalid", "true");
  const note = el("div", { class: "msg", id: `${testid}-msg`, "data-testid": testid }, message);
  input.setAttribute("aria-describedby", note.id);
  input.after(note);
}

export function clearMarks(root: HTMLElement): void {
  for (const e of root.querySelectorAll("[aria-invalid]")) {
    e.removeAttribute("aria-invalid");
    e.removeAttribute("aria-describedby");
  }
  for (const e of root.querySelectorAll(".msg, .row-msg")) e.remove();
  for (const e of root.querySelectorAll(".invalid-row")) e.classList.remove("invalid-row");
}

export class PointTable {
  private readonly table = el("table", { class: "points", "aria-label": "Control points and image points" });
  private readonly body = el("tbody");
  private readonly tableMsg = el("p", { class: "table-msg", "data-testid": "table-error", role: "status" });
  private mode: InputMode = "pixels";
  private rows: string[][] = [];
  private inputs: HTMLInputElement[][] = [];

  constructor(
    container: HTMLElement,
    private readonly onChange: () => void,
  ) {
    this.table.append(el("thead"), this.body);
    container.append(this.table, this.tableMsg);
    this.body.addEventListener("input", (e) => this.edited(e.target as HTMLInputElement));
    this.body.addEventListener("keydown", (e) => this.navigate(e));
    this.body.addEventListener("click", (e) => {
      const button = (e.target as HTMLElement).closest<HTMLButtonElement>("button[data-remove]");
      if (button) this.remove(Number(button.dataset.remove));
    });
  }

  /** The rows as typed (all six slots; the mode decides which are shown). */
  get values(): string[][] {
    return this.rows;
  }

  set(mode: InputMode, rows: string[][]): void {
    this.mode = mode;
    this.rows = rows.map((r) => [...r]);
    this.render();
  }

  addRow(): void {
    this.rows.push(emptyRow());
    this.render();
    this.inputs[this.rows.length - 1][0].focus();
    this.onChange();
  }

  /** Marks the cells and rows the issues name; other issues are left to the caller. */
  show(issues: Issue[]): void {
    clearMarks(this.body);
    this.tableMsg.textContent = "";
    for (const { place, message } of issues) {
      if (place.kind === "cell" && this.inputs[place.row]?.[place.col])
        markInput(this.inputs[place.row][place.col], message, `cell-error-${place.row}-${place.col}`);
      else if (place.kind === "row" && this.inputs[place.row]) this.markRow(place.row, message);
      else if (place.kind === "table") this.tableMsg.textContent = message;
    }
  }

  private markRow(row: number, message: string): void {
    const tr = this.inputs[row][0].closest("tr") as HTMLTableRowElement;
    tr.classList.add("invalid-row");
    for (const input of this.inputs[row].slice(0, 3)) input.setAttribute("aria-invalid", "true");
    const id = `row-error-${row}`;
    const existing = this.body.querySelector<HTMLElement>(`[data-testid="${id}"]`);
    if (existing) {
      existing.textContent += `; ${message}`;
      return;
    }
    const cell = el("td", { colspan: String(this.inputs[row].length + 2), id, "data-testid": id }, `Row ${row + 1}: ${message}`);
    tr.after(el("tr", { class: "row-msg" }, cell));
    for (const input of this.inputs[row]) input.setAttribute("aria-describedby", id);
  }

  private render(): void {
    const columns = columnsOf(this.mode);
    const head = this.table.tHead as HTMLTableSectionElement;
    head.replaceChildren(
      el("tr", {}, el("th", { scope: "col" }, "#"), ...columns.map((c) => el("th", { scope: "col" }, c)), el("th", { scope: "col" }, el("span", { class: "sr-only" }, "Remove"))),
    );
    const fragment = document.createDocumentFragment();
    const removable = this.rows.length > 3;
    this.inputs = this.rows.map((row, r) => {
      const inputs = columns.map((name, c) => {
        const input = el("input", {
          type: "text",
          inputmode: "decimal",
          autocomplete: "off",
          spellcheck: "false",
          "aria-label": `Row ${r + 1} ${name}`,
          "data-testid": `cell-${r}-${c}`,
          "data-row": String(r),
          "data-col": String(c),
        });
        input.value = row[c];
        return input;
      });
      const remove = el("button", { type: "button", class: "remove", "data-remove": String(r), "aria-label": `Remove row ${r + 1}`, title: "Remove this row" }, "×");
      remove.disabled = !removable;
      fragment.append(el("tr", {}, el("th", { scope: "row" }, String(r + 1)), ...inputs.map((i) => el("td", {}, i)), el("td", {}, remove)));
      return inputs;
    });
    this.body.replaceChildren(fragment);
  }

  private edited(input: HTMLInputElement): void {
    if (input.dataset.row === undefined) return;
    this.rows[Number(input.dataset.row)][Number(input.dataset.col)] = input.value;
    this.onChange();
  }

  private remove(row: number): void {
    this.rows.splice(row, 1);
    this.render();
    this.onChange();
  }

  /** Arrows move between cells (left/right only from the text's edge), Enter down, Shift+Enter up. */
  private navigate(e: KeyboardEvent): void {
    const input = e.target as HTMLInputElement;
    if (input.dataset.row === undefined || e.altKey || e.ctrlKey || e.metaKey) return;
    const r = Number(input.dataset.row), c = Number(input.dataset.col);
    // A fully selected cell (as after moving into it) lets the arrows leave at once.
    const all = input.selectionStart === 0 && input.selectionEnd === input.value.length;
    const atStart = all || (input.selectionStart === 0 && input.selectionEnd === 0);
    const atEnd = all || (input.selectionStart === input.value.length && input.selectionEnd === input.value.length);
    const width = this.inputs[0].length;
    const moves: Record<string, [number, number] | null> = {
      ArrowUp: [r - 1, c],
      ArrowDown: [r + 1, c],
      Enter: e.shiftKey ? [r - 1, c] : [r + 1, c],
      ArrowLeft: atStart ? (c > 0 ? [r, c - 1] : [r - 1, width - 1]) : null,
      ArrowRight: atEnd ? (c < width - 1 ? [r, c + 1] : [r + 1, 0]) : null,
    };
    const to = moves[e.key];
    if (!to) return;
    const target = this.inputs[to[0]]?.[to[1]];
    if (!target) return;
    e.preventDefault();
    target.focus();
    target.select();
  }
}
