// Talking to the server: every answer as { ok, status, body } (the body
// parsed as JSON, or { error: text }). The page's requests carry the
// server's token as the cookie the printed URL set; without it, where the
// server needs it, the answer is a 401 and the page says what to open.
export async function api(path, options) {
  const res = await fetch(path, options);
  const text = await res.text();
  let body;
  try { body = JSON.parse(text); } catch (e) { body = { error: text }; }
  return { ok: res.ok, status: res.status, body };
}
