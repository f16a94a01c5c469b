"""Who may do what on the OPC UA server: anonymous reads, listed users write over Basic256Sha256 only."""

from __future__ import annotations

import hashlib
import logging
from pathlib import Path

from console.profile.user_dir import config_dir
from console.shopfloor.passwords import check_password

log = logging.getLogger("mill-console.opcua")

# Requests an anonymous session may make: everything a reader or subscriber needs, no Write, no Call.
READ_REQUESTS = ("CreateSessionRequest", "CloseSessionRequest", "ActivateSessionRequest", "ReadRequest",
                 "BrowseRequest", "BrowseNextRequest", "GetEndpointsRequest", "FindServersRequest",
                 "TranslateBrowsePathsToNodeIdsRequest", "CreateSubscriptionRequest", "ModifySubscriptionRequest",
                 "DeleteSubscriptionsRequest", "TransferSubscriptionsRequest", "CreateMonitoredItemsRequest",
                 "ModifyMonitoredItemsRequest", "DeleteMonitoredItemsRequest", "PublishRequest",
                 "RepublishRequest", "CloseSecureChannelRequest", "SetMonitoringModeRequest",
                 "SetPublishingModeRequest", "RegisterNodesRequest", "UnregisterNodesRequest")
WRITE_REQUESTS = ("CallRequest",)
APPLICATION_URI = "urn:mill-console:server"      # every remote action is a method; no variable is writable


def pki_dir() -> Path:
    return config_dir() / "opcua"


def trusted_dir() -> Path:
    """Client certificates (DER) the operator has trusted; `mill-console opcua trust CERT` copies one here."""
    return pki_dir() / "trusted"


def fingerprint(der: bytes) -> str:
    return hashlib.sha256(der).hexdigest()


def _type_ids(names) -> set:
    from asyncua import ua
    return {ua.NodeId(getattr(ua.ObjectIds, f"{n}_Encoding_DefaultBinary")) for n in names}


class MachineRules:
    """asyncua permission ruleset: reads for all, calls for listed users only; remembers who called last."""

    def __init__(self):
        from asyncua.crypto.permission_rules import UserRole
        self._reads = _type_ids(READ_REQUESTS)
        self._writes = _type_ids(WRITE_REQUESTS)
        self._user_role = UserRole.User
        self.last_caller = ""

    def check_validity(self, user, action_type, body) -> bool:
        if action_type in self._reads:
            return True
        if action_type in self._writes and user is not None and user.role == self._user_role and user.name:
            self.last_caller = user.name
            return True
        log.warning("refused %s from %s", _short(action_type), getattr(user, "name", None) or "anonymous")
        return False


def _short(action_type) -> str:
    return str(getattr(action_type, "Identifier", action_type))


class MachineUsers:
    """asyncua user manager: a user name and password count only on a signed and encrypted channel."""

    def __init__(self, users):
        self.users = {u.name: u.password_pbkdf2 for u in users}

    def get_user(self, iserver, username=None, password=None, certificate=None):
        from asyncua.crypto.permission_rules import User, UserRole
        if username is None:
            return User(role=UserRole.Anonymous)
        if not certificate:                 # asyncua passes b"" for a channel without security
            log.warning("refused user %r: a password is accepted only over Basic256Sha256 SignAndEncrypt", username)
            return None
        stored = self.users.get(username)
        if stored is None or not check_password(password or "", stored):
            log.warning("refused user %r: wrong user name or password", username)
            return None
        log.info("user %r signed in", username)
        return User(role=UserRole.User, name=username)


def make_certificate_validator(trust_dir: Path):
    """A client certificate must be one the operator trusted (copied into trust_dir); others are refused."""

    async def validate(cert, app_description) -> None:
        from asyncua import ua
        from asyncua.server.internal_session import ServiceError
        from cryptography.hazmat.primitives.serialization import Encoding
        der = cert.public_bytes(Encoding.DER)
        trusted = {fingerprint(p.read_bytes()) for p in trust_dir.glob("*.der")} if trust_dir.is_dir() else set()
        if fingerprint(der) not in trusted:
            log.warning("refused client certificate %s (%s): not trusted; `mill-console opcua trust FILE` trusts it",
                        fingerprint(der)[:16], getattr(app_description, "ApplicationUri", "?"))
            raise ServiceError(ua.StatusCodes.BadCertificateUntrusted)

    return validate


async def server_certificate(host: str) -> tuple[Path, Path]:
    """(key PEM, certificate DER), created on first use in the user's config dir."""
    from asyncua.crypto.cert_gen import setup_self_signed_certificate
    from cryptography.x509.oid import ExtendedKeyUsageOID
    pki = pki_dir()
    pki.mkdir(parents=True, exist_ok=True)
    key, cert = pki / "server_key.pem", pki / "server_cert.der"
    import socket
    await setup_self_signed_certificate(key, cert, APPLICATION_URI, socket.gethostname(),
                                        [ExtendedKeyUsageOID.SERVER_AUTH], {"commonName": "mill-console"})
    key.chmod(0o600)
    return key, cert
