"""Closed word classes of English the parser relies on (all lower case, all immutable)."""

from __future__ import annotations

from types import MappingProxyType

__all__ = [
    "SUBORDINATORS",
    "MULTIWORD_SUBORDINATORS",
    "SEQUENCE_FILLERS",
    "FILLERS",
    "PRONOUNS",
    "ADDRESSEES",
    "NOT_VERBS",
    "BLOCKS_VERB",
    "PARTICLES",
    "SAY_VERBS",
    "ADDRESS_VERBS",
    "HEAR_VERBS",
    "HEAR_SKIP",
    "SPEECH_OPENERS",
    "JOINERS",
    "NUMBERS",
    "AUXILIARIES",
    "NARRATIVE_CUES",
    "EDGE_WORDS",
    "COMMAND_CUES",
]

SUBORDINATORS = frozenset({"when", "whenever", "if", "once", "after", "before", "until", "unless"})
"""One-word openers of an event/condition clause."""

MULTIWORD_SUBORDINATORS = (("as", "soon", "as"), ("as", "long", "as"))
"""Openers of several words, matched before the one-word ones."""

SEQUENCE_FILLERS = frozenset({("after", "that"), ("after", "this"), ("before", "that"), ("after", "which")})
"""Openers followed by these words are sequencing ("after that, ..."), not event clauses."""

FILLERS = frozenset(
    {
        "please", "kindly", "now", "then", "also", "just", "first", "next", "finally", "afterwards",
        "and", "or", "so", "ok", "okay", "hey", "hi", "robot", "again", "too", "really", "quickly",
        "carefully", "slowly", "immediately", "right", "always", "maybe", "thanks", "thank",
    }
)
"""Words that never head a command, even if WordNet lists a verb sense for them ("please")."""

PRONOUNS = frozenset(
    {
        "i", "me", "my", "mine", "myself", "you", "your", "yours", "yourself", "he", "him", "his",
        "she", "her", "hers", "it", "its", "we", "us", "our", "they", "them", "their", "theirs",
        "this", "that", "these", "those", "someone", "somebody", "anyone", "anybody", "everyone",
        "everybody", "nobody", "something", "anything", "everything", "nothing", "one", "people",
        "there", "here", "who", "whom", "what", "which", "where",
    }
)
"""Pronouns (and pro-forms): an argument named by one of them is left as a hole."""

ADDRESSEES = frozenset({"me", "you", "him", "her", "us", "them", "someone", "somebody", "everyone", "everybody", "people"})
"""Pronouns that can be the person spoken to ("tell them ...", "ask her ...")."""

NOT_VERBS = frozenset(
    {
        "a", "an", "the", "some", "any", "all", "every", "each", "no", "not", "never", "many", "much",
        "am", "is", "are", "was", "were", "be", "been", "being", "do", "does", "did", "have", "has",
        "had", "can", "could", "will", "would", "shall", "should", "may", "might", "must", "let",
        "to", "of", "in", "on", "at", "by", "for", "with", "from", "into", "onto", "about", "around",
        "over", "under", "through", "inside", "outside", "near", "behind", "between", "across", "along",
        "up", "down", "out", "off", "away", "back", "home", "but", "because", "as", "than", "while",
        "yes", "yeah", "nope", "hello", "goodbye", "bye",
    }
    | SUBORDINATORS
    | FILLERS
    | PRONOUNS
)
"""Words that are never taken for a verb, whatever WordNet says ("do", "back", "home")."""

BLOCKS_VERB = frozenset(
    {
        "a", "an", "the", "my", "your", "his", "her", "its", "our", "their", "these",
        "those", "some", "any", "every", "each", "no", "of", "in", "on", "at", "by", "for",
        "with", "from", "into", "onto", "about", "around", "over", "under", "through", "inside",
        "outside", "near", "behind", "between", "across", "along", "big", "small", "little", "other",
    }
)
"""A word right after one of these is a noun, not a verb ("the house", "in boxes")."""

PARTICLES = frozenset(
    {"up", "down", "in", "out", "off", "on", "away", "back", "around", "over", "through", "along", "aside", "about", "by", "together"}
)
"""Verb particles: "pick up", "put away", "bring in", "bring them in"."""

SAY_VERBS = frozenset({"say", "speak", "shout", "yell", "whisper", "announce", "repeat", "reply", "answer", "respond", "exclaim", "utter", "ask"})
"""Verbs directly followed by what is said: "say hello", "ask would you like some tea"."""

ADDRESS_VERBS = frozenset({"tell", "ask", "warn", "remind", "inform"})
"""Verbs that take the person spoken to first; speech follows only after that person ("tell them hello")."""

HEAR_VERBS = frozenset({"hear"})
"""In an event clause, hearing speech is the trigger of someone saying it: "if you hear yes" -> say("yes")."""

HEAR_SKIP = frozenset({"someone", "somebody", "anyone", "them", "him", "her", "people", "say", "says", "saying"})
"""Words between "hear" and what is heard: "when you hear someone say yes"."""

SPEECH_OPENERS = frozenset({"that", ":"})
"""Words dropped at the start of speech: "tell them that dinner is ready"."""

JOINERS = frozenset({"and", "then", ","})
"""Words that may end unquoted speech when a command verb follows: "say hello and go to the kitchen"."""

NUMBERS = MappingProxyType({
    "one": "1", "two": "2", "three": "3", "four": "4", "five": "5",
    "six": "6", "seven": "7", "eight": "8", "nine": "9", "ten": "10",
})
"""Number words read as digits when matching entity names ("aisle one" -> aisle_1)."""

AUXILIARIES = frozenset(
    {"am", "is", "are", "was", "were", "be", "been", "being", "do", "does", "did", "have", "has", "had",
     "can", "could", "will", "would", "shall", "should", "may", "might", "must"}
)
"""Auxiliaries and copulas: enough of a verb to make "when the person is in the kitchen" an event clause."""

NARRATIVE_CUES = frozenset({"about", "of", "story", "stories", "tale", "tales", "joke", "jokes", "directions", "news"})
"""After "tell <person>", one of these among the next two words means a narrative follows, not speech."""

EDGE_WORDS = frozenset({"and", "or", "then"})
"""Joining words trimmed from the edges of a clause."""

COMMAND_CUES = frozenset({"please", "kindly", "then", ","})
"""Words that end an event clause and start the command that follows ("when I arrive, ...")."""
