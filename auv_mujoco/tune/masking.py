"""Storage URLs as shown: the password of a database URL never leaves the process.

Every message, printed summary and written file names a storage by :func:`masked`:
whatever sits between the user name and the last ``@`` of a URL-like string
(``scheme:[//]user:password@host...``) is shown as ``***``, whether or not the URL
parses (a password may hold ``@``, ``/`` or ``:``). Text that comes from elsewhere (a
driver's error) goes through :func:`scrubbed`, which shows the URL masked and removes
the password itself where it appears as a whole word.
"""

from __future__ import annotations

import re
from urllib.parse import unquote

__all__ = ["masked", "scrubbed"]

_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:/*")
MIN_SCRUBBED = 4  # shorter passwords are removed only inside the URL itself


def _split(url: str) -> tuple[str, str, str, str] | None:
    """``(scheme and slashes, user, password, '@' and the rest)``, or None when ``url``
    holds no ``user:password@``."""
    scheme = _SCHEME.match(url)
    at = url.rfind("@")
    if scheme is None or at < scheme.end():
        return None
    userinfo = url[scheme.end():at]
    if ":" not in userinfo:
        return None
    user, password = userinfo.split(":", 1)
    return url[:scheme.end()], user, password, url[at:]


def masked(url: object) -> object:
    """``url`` with its password shown as ``***`` (anything else unchanged)."""
    if not isinstance(url, str):
        return url
    parts = _split(url)
    if parts is None:
        return url
    scheme, user, _, rest = parts
    return f"{scheme}{user}:***{rest}"


def scrubbed(text: str, url: object) -> str:
    """``text`` with ``url`` shown masked, and its password (as written and decoded)
    removed where it appears as a whole word of at least :data:`MIN_SCRUBBED`
    characters."""
    if not isinstance(url, str):
        return text
    parts = _split(url)
    if parts is None:
        return text
    text = text.replace(url, str(masked(url)))
    for password in {parts[2], unquote(parts[2])}:
        if len(password) >= MIN_SCRUBBED:
            text = re.sub(rf"(?<![\w]){re.escape(password)}(?![\w])", "***", text)
    return text
