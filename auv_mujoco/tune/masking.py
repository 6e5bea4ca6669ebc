"""Storage URLs as shown: the password of a database URL never leaves the process.

Every message, printed summary and written file names a storage by :func:`masked`
(SQLAlchemy's own rendering with the password hidden, ``postgresql://user:***@host/db``);
text that comes from elsewhere (a driver's error) goes through :func:`scrubbed`, which
also removes the password itself wherever it appears.
"""

from __future__ import annotations

import re

__all__ = ["masked", "scrubbed"]

_USERINFO = re.compile(r"(//[^/@:]*):[^/@]*@")


def _password(url: str) -> str | None:
    try:
        from sqlalchemy.engine import make_url

        return make_url(url).password
    except Exception:  # noqa: BLE001 - not a URL SQLAlchemy reads: no password of its own
        match = re.search(r"//[^/@:]*:([^/@]*)@", url)
        return match.group(1) if match else None


def masked(url: object) -> object:
    """``url`` with its password shown as ``***`` (anything else unchanged)."""
    if not isinstance(url, str) or "://" not in url:
        return url
    try:
        from sqlalchemy.engine import make_url

        parsed = make_url(url)
        if parsed.password is None:
            return url
        return parsed.render_as_string(hide_password=True)
    except Exception:  # noqa: BLE001 - malformed: hide whatever sits where a password goes
        return _USERINFO.sub(r"\1:***@", url)


def scrubbed(text: str, url: object) -> str:
    """``text`` with ``url`` shown masked and its password removed wherever it appears."""
    if not isinstance(url, str) or "://" not in url:
        return text
    text = text.replace(url, str(masked(url)))
    password = _password(url)
    if password:
        text = text.replace(str(password), "***")
    return text
