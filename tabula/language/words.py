"""Closed word classes of English the parser relies on (all lower case, all immutable)."""

from __future__ import annotations

from types import MappingProxyType

__all__ = [
    "SUBORDINATORS",
    "MULTIWORD_SUBORDINATORS",
    "SEQUENCE_FILLERS",
    "FILLERS",
    "MANNER_WORDS",
    "HEDGES",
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
    "NEGATORS",
    "NEGATION_GAP",
    "NEGATION_CANCELLERS",
    "AVOID_PHRASES",
    "EXCLUDERS",
    "RELATIONS",
    "FRAME_VERBS",
    "ASPECT_VERBS",
    "PATROL_VERBS",
    "PATROL_ADVERBS",
    "PATROL_PHRASES",
    "CHECK_VERBS",
    "CATEGORY_NOUNS",
    "COUNT_WORDS",
    "COUNT_NOUNS",
    "MAX_REPEAT",
    "GREETINGS",
    "VERBS_BUT_BEFORE_YOU",
    "PRO_SPEECH",
    "DELIVERY_VERBS",
    "ESCORT_VERBS",
    "NARRATIVE_DELIVERY_VERBS",
    "DESTINATION_PREPOSITIONS",
    "LOCATIVE_PREPOSITIONS",
    "PRONOUN_AGREEMENT",
    "CLOSED_WORDS",
]

SUBORDINATORS = frozenset({"when", "whenever", "if", "once", "after", "before", "until", "unless"})
"""One-word openers of an event/condition clause."""

MULTIWORD_SUBORDINATORS = (("as", "soon", "as"), ("as", "long", "as"), ("every", "time"), ("each", "time"))
"""Openers of several words, matched before the one-word ones."""

SEQUENCE_FILLERS = frozenset({("after", "that"), ("after", "this"), ("before", "that"), ("after", "which")})
"""Openers followed by these words are sequencing ("after that, ..."), not event clauses."""

FILLERS = frozenset(
    {
        "please", "kindly", "now", "then", "also", "just", "first", "next", "finally", "afterwards",
        "and", "or", "so", "ok", "okay", "hey", "hi", "robot", "again", "too", "really",
        "immediately", "right", "always", "thanks", "thank",
    }
)
"""Words that never head a command, even if WordNet lists a verb sense for them ("please"); with
:data:`MANNER_WORDS` and :data:`HEDGES`, which the reader passes over the same way but reports."""

MANNER_WORDS = frozenset(
    {
        "quickly", "slowly", "carefully", "gently", "quietly", "softly", "loudly", "safely", "fast", "hurriedly",
        "cautiously", "calmly", "silently", "smoothly", "properly", "neatly", "politely", "asap",
    }
)
"""Words that say how to do something: a program says what the robot does, not how, so each is reported
(docs/language.md, "Unused words"), never dropped as a filler."""

HEDGES = frozenset({"maybe", "perhaps", "possibly", "probably"})
"""Words that make a command uncertain: the program does it whatever they say, so each is reported."""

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

REPEATS = (("the", "same", "thing", "again"), ("the", "same", "again"), ("the", "same", "thing"), ("the", "same"),
           ("it", "again"), ("that", "again"), ("this", "again"), ("so", "again"))
"""Words after *do* that make it stand for the commands said before ("do the same with the groceries", "do it
again"), longest first."""

RELATIVE_PLACES = (("to", "the", "left", "of"), ("to", "the", "right", "of"), ("in", "front", "of"), ("next", "to"),
                   ("close", "to"), ("across", "from"), ("left", "of"), ("right", "of"), ("near",), ("beside",),
                   ("behind",), ("opposite",))
"""Words that say where by another place ("the room next to the kitchen", "put the toy behind the chest"),
longest first."""

GIVING_VERBS = frozenset({"give", "hand", "pass"})
"""Verbs the argument roles read as deliveries to a person though no action lists them ("give the person the
groceries")."""

COPULAS = frozenset({"is", "are", "was", "were", "be", "been", "being", "'s", "it's", "that's", "isn't", "aren't",
                     "wasn't", "weren't"})
"""Copulas: an unknown word after one is a remark ("it is dangerous"), and so is an entity said after a comma with
one after it ("..., the person is sleeping")."""

SUBJECTS = frozenset({"they", "he", "she", "it", "we", "i"})
"""Subject pronouns: a verb right after one, inside a command, is no command ("put the toys where they go")."""

SERIAL_VERBS = frozenset({"go", "come"})
"""Verbs that, right before another verb, only say the robot goes to do it ("go get the groceries", "come pick up
the toy"): the second verb is the command."""

SPEAKER = frozenset({"me", "us"})
"""The person speaking, as an argument ("bring me the groceries", "come to me"): someone the robot cannot locate."""

ADDRESSEES = frozenset({"me", "you", "him", "her", "us", "them", "someone", "somebody", "everyone", "everybody", "people"})
"""Pronouns that can be the person spoken to ("tell them ...", "ask her ...")."""

NOT_VERBS = frozenset(
    {
        "a", "an", "the", "some", "any", "all", "every", "each", "no", "not", "never", "many", "much",
        "am", "is", "are", "was", "were", "be", "been", "being", "do", "does", "did", "have", "has",
        "had", "can", "could", "will", "would", "shall", "should", "may", "might", "must", "let",
        "to", "of", "in", "on", "at", "by", "for", "with", "from", "into", "onto", "about", "around",
        "over", "under", "through", "inside", "outside", "near", "behind", "between", "across", "along",
        "up", "down", "out", "off", "away", "back", "home", "but", "because", "as", "than", "while", "except",
        "yes", "yeah", "nope", "hello", "goodbye", "bye",
    }
    | SUBORDINATORS
    | FILLERS
    | MANNER_WORDS
    | HEDGES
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
    {"up", "down", "in", "out", "off", "on", "away", "back", "around", "over", "through", "along", "aside", "about", "by", "together",
     "home"}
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

NEGATORS = frozenset({"not", "never", "don't", "dont", "doesn't", "didn't", "mustn't", "shouldn't", "can't", "cannot",
                      "won't", "shan't", "without"})
"""Words that negate the verb after them (compared as typed, lower case, with ' for ’)."""

NEGATION_GAP = frozenset({"please", "ever", "even", "just", "you", "i", "we", "to", "do", "robot", "at", "all",
                          "be", "want", "like", "need", "wish", "mind", "go", "and"})
"""Words that may stand between a negator and its verb: "don't you ever go", "I don't want you to go"."""

NEGATION_CANCELLERS = frozenset({"forget", "fail", "hesitate", "neglect", "stop"})
"""A negated one of these makes the next verb positive: "don't forget to say goodbye"."""

AVOID_PHRASES = (
    ("stay", "away", "from"), ("keep", "away", "from"), ("stay", "out", "of"), ("keep", "out", "of"),
    ("steer", "clear", "of"), ("keep", "clear", "of"), ("stay", "clear", "of"), ("keep", "off"), ("stay", "off"),
    ("avoid", "going", "to"), ("avoid", "going", "into"), ("avoid", "entering"), ("avoid",),
)
"""Verbs (and phrases) meaning "never be at": their places become an avoid constraint."""

EXCLUDERS = (("but", "not"), ("and", "not"), ("except", "for"), ("other", "than"), ("apart", "from"), ("not",),
             ("except",), ("excluding",), ("but", "never"))
"""Words that exclude the entities after them from the command: "go to the kitchen but not the garage"."""

RELATIONS = MappingProxyType({"before": "before", "after": "after", "until": "until", "till": "until"})
"""Order words inside a command ("go to a before b") or opening an event clause."""

FRAME_VERBS = frozenset({"want", "like", "need", "wish", "love", "remember", "forget", "fail", "hesitate", "neglect",
                         "try", "mind", "make", "sure", "ensure", "able", "allowed", "supposed", "going", "gonna",
                         "wanna", "have", "please", "would", "let"})
"""Verbs that frame the command after them ("I want you to ...", "make sure to ..."): never reported unused."""

ASPECT_VERBS = frozenset({"keep", "continue", "start", "begin", "go"})
"""Verbs that frame a gerund after them ("keep checking", "go on patrolling"): not reported when one follows."""

PATROL_VERBS = frozenset({"patrol", "monitor", "guard", "circle", "sweep", "survey", "loop"})
"""Verbs that mean keep visiting by themselves: their places become a patrol constraint (and moves)."""

PATROL_ADVERBS = frozenset({"repeatedly", "regularly", "continuously", "constantly", "periodically", "forever"})
"""Adverbs that make the motion or check beside them a patrol ("repeatedly visit the hallway")."""

PATROL_ADVERB_PHRASES = (("back", "and", "forth"), ("to", "and", "fro"), ("over", "and", "over"))
"""The same in several words ("go back and forth between the kitchen and the bedroom")."""

PATROL_PHRASES = (("keep", "an", "eye", "on"), ("keep", "watch", "over"), ("keep", "watch", "on"), ("watch", "over"),
                  ("keep", "checking", "on"), ("keep", "checking"), ("keep", "visiting"), ("keep", "going", "to"),
                  ("keep", "going", "back", "to"), ("keep", "coming", "back", "to"), ("keep", "patrolling"),
                  ("keep", "monitoring"), ("keep", "on", "checking"), ("continue", "checking"), ("continue", "patrolling"),
                  ("keep", "inspecting"), ("keep", "walking"), ("keep", "circling"))
"""Phrases that mean keep visiting the places after them: a patrol constraint (and one move each)."""

CHECK_VERBS = frozenset({"check", "inspect", "watch", "visit", "look", "see", "examine", "monitor", "patrol", "guard",
                         "survey", "sweep", "circle", "go", "walk", "come"})
"""In a patrol, these verbs mean going to the place ("keep checking the hallway" -> moveTo(hallway))."""

CATEGORY_NOUNS = frozenset({
    "story", "stories", "tale", "tales", "joke", "jokes", "thing", "things", "item", "items", "object", "objects",
    "stuff", "room", "rooms", "place", "places", "area", "areas", "spot", "way", "time", "times", "everywhere",
    "anywhere", "somewhere", "else", "house", "while", "minute", "minutes", "moment", "second", "seconds",
})
"""Nouns that stand for any entity of a category ("a story", "every room"), never reported unused.
"house" is here: "Move around the house" (the reference suite) names the whole world."""

COUNT_WORDS = MappingProxyType({"once": 1, "twice": 2, "thrice": 3})
"""Counts said in one word; "N times" / "<number word> times" are counts too."""

COUNT_NOUNS = frozenset({"times", "time"})
"""The noun of a count: "three times"."""

MAX_REPEAT = 10
"""The largest count a command is repeated by ("say hello 3 times"); a larger count is reported, not obeyed."""

GREETINGS = MappingProxyType({"greet": "Hello!", "hail": "Hello!", "salute": "Hello!", "welcome": "Welcome!",
                              "farewell": "Goodbye!", "thank": "Thank you!"})
"""Speech verbs said without words: the fixed text a robot says for them ("greet them" -> say("Hello!"))."""

PRO_SPEECH = frozenset({"otherwise", "so", "something", "anything", "else", "differently", "it", "that", "this"})
"""Words that stand for speech without saying it: unquoted speech of these alone is none ("unless I tell you
otherwise" waits for no word "otherwise"; "say something" says nothing), and an unused one is a word."""

VERBS_BUT_BEFORE_YOU = frozenset({"thank"})
"""Fillers that are verbs unless *you* follows: "thank you" is politeness, "thank the person" a greeting."""

DELIVERY_VERBS = frozenset({"take", "bring", "carry", "move", "deliver", "hand", "give", "pass", "transport", "return",
                            "bring back", "take back"})
"""Verbs that deliver an item to a place or a person: "take X to Y" -> grab(X), put(X, Y)."""

ESCORT_VERBS = frozenset({"take", "bring", "escort", "guide", "walk", "lead", "accompany", "show", "direct", "help",
                          "usher", "conduct"})
"""Verbs that take a person somewhere: "escort the visitor to the elevator" -> moveTo(visitor), moveTo(elevator)."""

NARRATIVE_DELIVERY_VERBS = frozenset({"deliver", "bring", "take", "give", "pass", "relay", "convey", "send", "read"})
"""Verbs that deliver a narrative to a person: "deliver the message to the person" -> tell(message)."""

DESTINATION_PREPOSITIONS = frozenset({"to", "into", "onto", "inside", "toward", "towards"})
"""Prepositions before the destination of a delivery or an escort."""

LOCATIVE_PREPOSITIONS = frozenset({"to", "into", "onto", "in", "inside", "on", "at", "from", "through", "toward",
                                   "towards", "near", "around", "by", "past", "across", "along", "outside", "behind"})
"""Prepositions before a place: an unknown word after one is reported as a place."""

PRONOUN_AGREEMENT = MappingProxyType({"it": "thing", "one": "thing", "them": "any", "her": "person", "him": "person"})
"""Pronouns resolved to an earlier entity ("bring one": one more of what was named), and what they agree with: ``thing`` is a singular non-person,
``person`` an entity of category person, ``any`` either."""

CLOSED_WORDS = (NOT_VERBS | PARTICLES | PRONOUNS | AUXILIARIES | FRAME_VERBS | CATEGORY_NOUNS | COMMAND_CUES
                | frozenset(COUNT_WORDS) | COUNT_NOUNS | {"not", "never", "without", "only", "also", "ever", "even",
                "till", "except", "excluding", "than", "other", "apart", "instead", "there", "here", "every", "each",
                "all", "any", "some", "very", "more", "less", "least", "most", "same", "next", "last", "first",
                "second", "third", "one", "both", "either", "neither", "nor", "or", "but", "and", "whether", "how",
                "why", "go", "going", "on", "back", "away", "clear", "like", "yourself", "sure", "well", "shortly",
                "soon", "later", "until", "around", "towards", "toward", "upon", "within", "per", "via", "s"})
"""Words never reported as unused: grammar, fillers, frames, pronouns, counts and category nouns."""
