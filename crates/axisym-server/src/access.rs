//! Who may ask: the Host allow-list (against DNS rebinding), the checks on
//! every request that is not a read (against cross-site requests), the
//! token of each start, and the security headers of every answer.
//!
//! | check | on | refusal |
//! |---|---|---|
//! | `Host` is `localhost`, `127.0.0.1`, `[::1]` or the bound address with the port, or a name of [`Access::allow_host`] | every request, page and API | 403 |
//! | `Origin`, when sent, is this server's; `Sec-Fetch-Site`, when sent, is `same-origin` | every method but `GET`/`HEAD` | 403 |
//! | `Content-Type`, when sent, is `application/json` or `application/toml` | every method but `GET`/`HEAD` | 415 |
//! | the token ([`Token`]), as a cookie, `Authorization: Bearer` or `X-Axisym-Token` | every `/api/` route when [`Access::token_required`] | 401 (none), 403 (wrong) |
//!
//! The page opened as `/?token=…` with the right token answers a redirect
//! to `/` that sets the token as an `HttpOnly`, `SameSite=Strict` cookie
//! (named after the port: cookies do not tell ports apart), so that the
//! token leaves the address bar and the page's own requests carry it.

use crate::error::ApiError;
use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, HeaderValue, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::net::{IpAddr, Ipv4Addr, Ipv6Addr, SocketAddr};
use std::sync::Arc;
use subtle::ConstantTimeEq;

/// The page's Content-Security-Policy: its own scripts, styles and
/// connections only, no inline script, never framed.
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'none'; script-src 'self'; \
     style-src 'self'; img-src 'self' data: blob:; connect-src 'self'; base-uri 'none'; \
     form-action 'none'; frame-ancestors 'none'";

/// The header a script may send the token in (besides `Authorization: Bearer`).
pub const TOKEN_HEADER: &str = "x-axisym-token";

/// The random token of one start: 32 bytes from the operating system's
/// generator, written as 64 hexadecimal digits.
#[derive(Clone, PartialEq, Eq)]
pub struct Token(String);

impl Token {
    /// A new token from the operating system's random generator.
    ///
    /// # Errors
    ///
    /// The generator's error (no source of randomness).
    ///
    /// ```
    /// let t = axisym_server::access::Token::random().unwrap();
    /// assert_eq!(t.as_str().len(), 64);
    /// ```
    pub fn random() -> Result<Self, getrandom::Error> {
        let mut bytes = [0_u8; 32];
        getrandom::fill(&mut bytes)?;
        Ok(Token(bytes.iter().map(|b| format!("{b:02x}")).collect()))
    }

    /// The token's text.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// Whether `candidate` is the token (compared in constant time).
    pub fn matches(&self, candidate: &str) -> bool {
        candidate.len() == self.0.len() && bool::from(candidate.as_bytes().ct_eq(self.0.as_bytes()))
    }
}

impl std::fmt::Debug for Token {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Token(…)")
    }
}

/// A name in `--allow-host` that is not a host name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "`{0}` is not a host name (letters, digits, `-` and `.`, or an IP address; no port, no scheme)"
)]
pub struct BadHostName(pub String);

/// Who may ask this server: the host names it answers to, and its token.
#[derive(Debug, Clone)]
pub struct Access {
    bound: SocketAddr,
    names: Vec<String>,
    token: Token,
    token_required: bool,
}

impl Access {
    /// The access of a server bound to `bound`: the loopback names and the
    /// bound address (with its port) are allowed; the token is required
    /// unless `bound` is a loopback address.
    ///
    /// ```
    /// use axisym_server::access::{Access, Token};
    /// let a = Access::new("127.0.0.1:8080".parse().unwrap(), Token::random().unwrap());
    /// assert!(!a.token_required());
    /// assert_eq!(a.url(), "http://127.0.0.1:8080");
    /// ```
    pub fn new(bound: SocketAddr, token: Token) -> Self {
        Access {
            bound,
            names: Vec::new(),
            token_required: !bound.ip().is_loopback(),
            token,
        }
    }

    /// Allows a host name too (any port: a proxy in front may present its
    /// own), as `--allow-host` does.
    ///
    /// # Errors
    ///
    /// [`BadHostName`] for anything but a host name or an IP address.
    pub fn allow_host(mut self, name: &str) -> Result<Self, BadHostName> {
        let lower = name.to_ascii_lowercase();
        let ip = lower.trim_start_matches('[').trim_end_matches(']');
        let valid = ip.parse::<IpAddr>().is_ok()
            || (!lower.is_empty()
                && lower.len() <= 253
                && lower.split('.').all(|label| {
                    !label.is_empty()
                        && label.len() <= 63
                        && label.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
                }));
        if !valid {
            return Err(BadHostName(name.to_owned()));
        }
        self.names.push(match ip.parse::<IpAddr>() {
            Ok(IpAddr::V6(v6)) => format!("[{v6}]"),
            Ok(v4) => v4.to_string(),
            Err(_) => lower,
        });
        Ok(self)
    }

    /// Requires the token on loopback too (off loopback it always is).
    pub fn require_token(mut self, yes: bool) -> Self {
        self.token_required = yes || !self.bound.ip().is_loopback();
        self
    }

    /// Whether every `/api/` route needs the token.
    pub fn token_required(&self) -> bool {
        self.token_required
    }

    /// The token of this start.
    pub fn token(&self) -> &Token {
        &self.token
    }

    /// The address the server is bound to.
    pub fn bound(&self) -> SocketAddr {
        self.bound
    }

    /// The URL to open: the bound address (127.0.0.1 when bound to every
    /// address), with `/?token=…` when the token is required.
    pub fn url(&self) -> String {
        let ip = match self.bound.ip() {
            IpAddr::V4(v4) if v4.is_unspecified() => IpAddr::V4(Ipv4Addr::LOCALHOST),
            IpAddr::V6(v6) if v6.is_unspecified() => IpAddr::V6(Ipv6Addr::LOCALHOST),
            ip => ip,
        };
        let base = format!("http://{}", SocketAddr::new(ip, self.bound.port()));
        if self.token_required {
            format!("{base}/?token={}", self.token.as_str())
        } else {
            base
        }
    }

    /// The cookie that carries the token (one per port).
    pub fn cookie_name(&self) -> String {
        format!("axisym-token-{}", self.bound.port())
    }

    /// Whether `authority` (`host[:port]`, as in `Host`) names this server.
    pub fn allows_host(&self, authority: &str) -> bool {
        let Some((host, port)) = split_authority(authority) else {
            return false;
        };
        if self.names.contains(&host) {
            return true;
        }
        if port != self.bound.port() {
            return false;
        }
        let ip = host
            .trim_start_matches('[')
            .trim_end_matches(']')
            .parse::<IpAddr>();
        match ip {
            // an address cannot be rebound; bound to every address, every
            // address of the machine is the bound one
            Ok(ip) => ip.is_loopback() || ip == self.bound.ip() || self.bound.ip().is_unspecified(),
            Err(_) => host == "localhost",
        }
    }

    /// Whether `origin` (an `Origin` header) is this server's own page.
    fn allows_origin(&self, origin: &str) -> bool {
        let (scheme, authority) = match origin.split_once("://") {
            Some(parts) => parts,
            None => return false,
        };
        let Some((host, _)) = split_authority(authority) else {
            return false;
        };
        match scheme {
            "http" => self.allows_host(authority),
            // a TLS proxy in front, under a name of --allow-host
            "https" => self.names.contains(&host),
            _ => false,
        }
    }

    /// Checks a request; the refusal when it may not be answered.
    ///
    /// # Errors
    ///
    /// [`ApiError::Forbidden`], [`ApiError::Unauthorized`] or
    /// [`ApiError::UnsupportedMediaType`], as the module's table says.
    pub fn check(&self, method: &Method, path: &str, headers: &HeaderMap) -> Result<(), ApiError> {
        let host = headers.get(header::HOST).map(|h| h.to_str().unwrap_or("?"));
        match host {
            None => return Err(ApiError::Forbidden("the request has no Host header".to_owned())),
            Some(h) if !self.allows_host(h) => {
                return Err(ApiError::Forbidden(format!(
                    "the host `{}` is not this server's (allowed: localhost, 127.0.0.1, [::1] and {} with port {}, and the names of --allow-host)",
                    crate::params::clip(h),
                    self.bound.ip(),
                    self.bound.port()
                )))
            }
            Some(_) => {}
        }
        if method != Method::GET && method != Method::HEAD {
            check_not_cross_site(self, headers)?;
        }
        if self.token_required && path.starts_with("/api/") {
            match presented_token(headers, &self.cookie_name()) {
                None => {
                    return Err(ApiError::Unauthorized(
                        "this server needs its token: open the URL that `axisym serve` printed (…/?token=…), or send it as `Authorization: Bearer TOKEN`".to_owned(),
                    ))
                }
                Some(t) if !self.token.matches(&t) => {
                    return Err(ApiError::Forbidden("the token is wrong".to_owned()))
                }
                Some(_) => {}
            }
        }
        Ok(())
    }
}

/// The cross-site checks of a request that may change something.
fn check_not_cross_site(access: &Access, headers: &HeaderMap) -> Result<(), ApiError> {
    if let Some(origin) = headers.get(header::ORIGIN) {
        let origin = origin.to_str().unwrap_or("?");
        if !access.allows_origin(origin) {
            return Err(ApiError::Forbidden(format!(
                "a request from another site (Origin `{}`) may not change this server",
                crate::params::clip(origin)
            )));
        }
    }
    if let Some(site) = headers.get("sec-fetch-site") {
        if !matches!(site.as_bytes(), b"same-origin" | b"none") {
            return Err(ApiError::Forbidden(format!(
                "a request from another page (Sec-Fetch-Site `{}`) may not change this server",
                site.to_str().unwrap_or("?")
            )));
        }
    }
    if let Some(kind) = headers.get(header::CONTENT_TYPE) {
        let essence = kind
            .to_str()
            .unwrap_or("")
            .split(';')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_lowercase();
        if essence != "application/json" && essence != "application/toml" {
            return Err(ApiError::UnsupportedMediaType(crate::params::clip(
                kind.to_str().unwrap_or("?"),
            )));
        }
    }
    Ok(())
}

/// The token a request carries: `Authorization: Bearer`, the token header,
/// or the cookie.
fn presented_token(headers: &HeaderMap, cookie: &str) -> Option<String> {
    if let Some(v) = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
    {
        if let Some(t) = v.strip_prefix("Bearer ") {
            return Some(t.trim().to_owned());
        }
    }
    if let Some(v) = headers.get(TOKEN_HEADER).and_then(|v| v.to_str().ok()) {
        return Some(v.trim().to_owned());
    }
    headers
        .get_all(header::COOKIE)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(';'))
        .filter_map(|pair| pair.trim().split_once('='))
        .find(|(name, _)| *name == cookie)
        .map(|(_, value)| value.to_owned())
}

/// `host[:port]` as (lowercase host, port; 80 when absent); `None` when
/// it cannot be read.
fn split_authority(authority: &str) -> Option<(String, u16)> {
    let a = authority.trim().to_ascii_lowercase();
    let (host, port) = if let Some(rest) = a.strip_prefix('[') {
        let (inside, after) = rest.split_once(']')?;
        let port = match after.strip_prefix(':') {
            Some(p) => Some(p),
            None if after.is_empty() => None,
            None => return None,
        };
        (format!("[{}]", inside.parse::<Ipv6Addr>().ok()?), port)
    } else {
        match a.rsplit_once(':') {
            Some((h, p)) => (h.to_owned(), Some(p)),
            None => (a.clone(), None),
        }
    };
    let port = match port {
        Some(p) => p.parse().ok()?,
        None => 80,
    };
    (!host.is_empty()).then_some((host, port))
}

/// The middleware: refuses what [`Access::check`] refuses, and answers the
/// page opened with `?token=` with the cookie and a redirect to `/`.
pub async fn guard(State(access): State<Arc<Access>>, request: Request, next: Next) -> Response {
    if let Err(e) = access.check(request.method(), request.uri().path(), request.headers()) {
        return e.into_response();
    }
    if request.uri().path() == "/" {
        if let Some(query) = request.uri().query() {
            let token = form_urlencoded::parse(query.as_bytes())
                .find(|(k, _)| k == "token")
                .map(|(_, v)| v.into_owned());
            if let Some(token) = token {
                if !access.token.matches(&token) {
                    return ApiError::Forbidden(
                        "the token is wrong: open the URL that `axisym serve` printed".to_owned(),
                    )
                    .into_response();
                }
                let cookie = format!(
                    "{}={}; HttpOnly; SameSite=Strict; Path=/",
                    access.cookie_name(),
                    access.token.as_str()
                );
                let mut response = StatusCode::SEE_OTHER.into_response();
                let headers = response.headers_mut();
                headers.insert(header::LOCATION, HeaderValue::from_static("/"));
                if let Ok(v) = HeaderValue::from_str(&cookie) {
                    headers.insert(header::SET_COOKIE, v);
                }
                return response;
            }
        }
    }
    next.run(request).await
}

#[cfg(test)]
mod tests {
    use super::*;

    fn access(bound: &str) -> Access {
        Access::new(
            bound.parse().expect("an address"),
            Token::random().expect("a token"),
        )
    }

    #[test]
    fn hosts_with_the_port_and_allowed_names() {
        let a = access("127.0.0.1:8080")
            .allow_host("Robot.Lab")
            .expect("a name");
        for ok in [
            "localhost:8080",
            "127.0.0.1:8080",
            "[::1]:8080",
            "LOCALHOST:8080",
            "robot.lab",
            "robot.lab:443",
        ] {
            assert!(a.allows_host(ok), "{ok}");
        }
        for bad in [
            "evil.example:8080",
            "localhost:8081",
            "localhost",
            "127.0.0.1",
            "10.0.0.1:8080",
            "[::1",
            "",
            ":8080",
            "localhost:99999",
        ] {
            assert!(!a.allows_host(bad), "{bad}");
        }
        let any = access("0.0.0.0:9000");
        assert!(any.allows_host("192.168.1.7:9000") && any.allows_host("[fe80::1]:9000"));
        assert!(!any.allows_host("myhost:9000"));
        assert!(any.token_required());
    }

    #[test]
    fn allow_host_refuses_what_is_not_a_name() {
        let a = access("127.0.0.1:8080");
        for bad in ["", "a b", "http://x", "x:80", "a..b", "*.example"] {
            assert!(a.clone().allow_host(bad).is_err(), "{bad}");
        }
        assert!(a
            .allow_host("::1")
            .expect("an address")
            .allows_host("[::1]:1"));
    }

    #[test]
    fn tokens_differ_and_match_only_themselves() {
        let (a, b) = (
            Token::random().expect("a token"),
            Token::random().expect("a token"),
        );
        assert_ne!(a, b);
        assert!(a.matches(a.as_str()) && !a.matches(b.as_str()) && !a.matches(""));
        assert!(a.as_str().chars().all(|c| c.is_ascii_hexdigit()));
    }
}
