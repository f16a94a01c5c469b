"""OPC UA access rules without a server: the [opcua] profile table, passwords, users, the permission ruleset."""

import pytest

from console.profile.errors import ProfileError
from console.profile.loader import PROFILE_DIR, parse_profile
from console.shopfloor.access import MachineRules, MachineUsers
from console.shopfloor.passwords import check_password, hash_password

LC30A = (PROFILE_DIR / "lc30a.toml").read_text()


def _with_opcua(table: str):
    return parse_profile(LC30A + "\n[opcua]\n" + table, "test.toml")


def test_no_opcua_table_means_loopback_and_no_users():
    p = parse_profile(LC30A, "lc30a.toml")
    assert (p.opcua.host, p.opcua.port, p.opcua.users) == ("127.0.0.1", 4840, ())
    assert p.opcua.is_loopback


def test_opcua_table_is_read_strictly():
    with pytest.raises(ProfileError) as err:
        _with_opcua('listen = "0.0.0.0"\nupdate_hz = 2\nusers = [{name = "bob"}]\nport = 1\n')
    text = str(err.value)
    assert "opcua.listen" in text and "HOST:PORT" in text
    assert "opcua.update_hz" in text
    assert "opcua.users[0]" in text
    assert "opcua.port: unknown key" in text


def test_listed_user_and_shop_address():
    hashed = hash_password("s3cret", iterations=1000)
    p = _with_opcua(f'listen = "10.0.0.5:4841"\nusers = [{{name = "op", password_pbkdf2 = "{hashed}"}}]\n')
    assert (p.opcua.host, p.opcua.port, p.opcua.is_loopback) == ("10.0.0.5", 4841, False)
    assert p.opcua.users[0].name == "op"


def test_password_hash_checks_and_refuses():
    hashed = hash_password("right", iterations=1000)
    assert check_password("right", hashed)
    assert not check_password("wrong", hashed)
    assert not check_password("right", "pbkdf2_sha256$1000$zz$00")      # malformed salt


def _users():
    p = _with_opcua(f'users = [{{name = "op", password_pbkdf2 = "{hash_password("pw", iterations=1000)}"}}]\n')
    return MachineUsers(p.opcua.users)


def test_a_password_counts_only_on_a_secured_channel():
    from asyncua.crypto.permission_rules import UserRole
    users = _users()
    assert users.get_user(None).role == UserRole.Anonymous
    assert users.get_user(None, "op", "pw", certificate=None) is None           # plain channel: refused
    assert users.get_user(None, "op", "pw", certificate=b"") is None            # (as asyncua passes it)
    assert users.get_user(None, "op", "bad", certificate=b"cert") is None        # wrong password
    assert users.get_user(None, "eve", "pw", certificate=b"cert") is None        # not listed
    user = users.get_user(None, "op", "pw", certificate=b"cert")
    assert (user.role, user.name) == (UserRole.User, "op")


def test_anonymous_may_read_but_not_call():
    from asyncua import ua
    from asyncua.crypto.permission_rules import User, UserRole
    rules = MachineRules()
    read = ua.NodeId(ua.ObjectIds.ReadRequest_Encoding_DefaultBinary)
    call = ua.NodeId(ua.ObjectIds.CallRequest_Encoding_DefaultBinary)
    write = ua.NodeId(ua.ObjectIds.WriteRequest_Encoding_DefaultBinary)
    anon = User(role=UserRole.Anonymous)
    op = User(role=UserRole.User, name="op")
    assert rules.check_validity(anon, read, None)
    assert not rules.check_validity(anon, call, None)
    assert not rules.check_validity(anon, write, None)
    assert not rules.check_validity(op, write, None)          # no variable is writable, by anyone
    assert rules.check_validity(op, call, None) and rules.last_caller == "op"
