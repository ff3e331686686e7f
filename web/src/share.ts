// Links and files: the URL hash holds the problem as deflated JSON in base64url (a few hundred
// points stay a few tens of kilobytes), and Export writes the interchange format.
import type { Problem } from "pnpkit";

const PREFIX = "#p=";

async function pipe(bytes: Uint8Array, stream: CompressionStream | DecompressionStream): Promise<Uint8Array> {
  const out = new Blob([bytes as BlobPart]).stream().pipeThrough(stream);
  return new Uint8Array(await new Response(out).arrayBuffer());
}

function toBase64url(bytes: Uint8Array): string {
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

function fromBase64url(text: string): Uint8Array {
  const s = atob(text.replace(/-/g, "+").replace(/_/g, "/"));
  return Uint8Array.from(s, (c) => c.charCodeAt(0));
}

export const exportText = (problem: Problem): string => JSON.stringify(problem);

export async function hashOf(problem: Problem): Promise<string> {
  return PREFIX + toBase64url(await pipe(new TextEncoder().encode(exportText(problem)), new CompressionStream("deflate-raw")));
}

/** The problem in a hash, null when the hash holds none; throws when it is damaged. */
export async function problemOfHash(hash: string): Promise<Problem | null> {
  if (!hash.startsWith(PREFIX)) return null;
  const bytes = await pipe(fromBase64url(hash.slice(PREFIX.length)), new DecompressionStream("deflate-raw"));
  return JSON.parse(new TextDecoder().decode(bytes)) as Problem;
}

/** Offers the problem as a file download. */
export function download(problem: Problem): void {
  const url = URL.createObjectURL(new Blob([exportText(problem) + "\n"], { type: "application/json" }));
  const a = document.createElement("a");
  a.href = url;
  a.download = `${problem.id || "pnpkit-problem"}.json`;
  a.click();
  URL.revokeObjectURL(url);
}
