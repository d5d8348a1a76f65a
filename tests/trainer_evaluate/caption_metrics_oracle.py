# Independent caption scores for test_caption_metrics.cpp: BLEU-1/4 from nltk's
# corpus_bleu (default settings), ROUGE-L and CIDEr-D written here from pycocoevalcap's
# Rouge and CiderScorer (the definitions trainer/evaluate/caption_metrics.h states).
# Usage: caption_metrics_oracle.py CORPUS.json, where the file holds
#   {"candidates": [str, ...], "references": [[str, ...], ...]};
# prints {"bleu1": x, "bleu4": x, "rouge_l": x, "cider": x} on stdout.
import json
import math
import re
import sys
import warnings
from collections import Counter

from nltk.translate.bleu_score import corpus_bleu


def tokens(text):
    words = (t.lower().strip("'") for t in re.findall(r"[A-Za-z0-9']+", text))
    return [w for w in words if w]


def ngram_counts(words, n_max=4):
    counts = Counter()
    for n in range(1, n_max + 1):
        for i in range(len(words) - n + 1):
            counts[tuple(words[i:i + n])] += 1
    return counts


def lcs(a, b):
    table = [[0] * (len(b) + 1) for _ in range(len(a) + 1)]
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            if a[i - 1] == b[j - 1]:
                table[i][j] = table[i - 1][j - 1] + 1
            else:
                table[i][j] = max(table[i - 1][j], table[i][j - 1])
    return table[len(a)][len(b)]


def rouge_l(cand, refs, beta=1.2):
    if not cand:
        return 0.0
    prec = max(lcs(r, cand) / len(cand) for r in refs)
    rec = max(lcs(r, cand) / len(r) for r in refs)
    if prec == 0 or rec == 0:
        return 0.0
    return (1 + beta ** 2) * prec * rec / (rec + beta ** 2 * prec)


def cider_d(cands, refs_list, n_max=4, sigma=6.0):
    df = Counter()
    for refs in refs_list:
        for gram in set(g for r in refs for g in ngram_counts(r, n_max)):
            df[gram] += 1
    log_items = math.log(len(cands))

    def vector(words):
        vec = [dict() for _ in range(n_max)]
        norm = [0.0] * n_max
        for gram, tf in ngram_counts(words, n_max).items():
            w = tf * (log_items - math.log(max(1.0, df[gram])))
            vec[len(gram) - 1][gram] = w
            norm[len(gram) - 1] += w * w
        # pycocoevalcap's length is the bigram count.
        return vec, [math.sqrt(x) for x in norm], max(0, len(words) - 1)

    scores = []
    for cand, refs in zip(cands, refs_list):
        vh, nh, lh = vector(cand)
        per_order = [0.0] * n_max
        for ref in refs:
            vr, nr, lr = vector(ref)
            delta = float(lh - lr)
            for n in range(n_max):
                val = sum(min(w, vr[n].get(g, 0.0)) * vr[n].get(g, 0.0) for g, w in vh[n].items())
                if nh[n] != 0 and nr[n] != 0:
                    val /= nh[n] * nr[n]
                per_order[n] += val * math.exp(-(delta ** 2) / (2 * sigma ** 2))
        scores.append(sum(per_order) / n_max / len(refs) * 10.0)
    return sum(scores) / len(scores)


def main():
    corpus = json.load(open(sys.argv[1]))
    cands = [tokens(c) for c in corpus["candidates"]]
    refs = [[tokens(r) for r in rs] for rs in corpus["references"]]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # nltk's zero-match warning would spoil stdout
        bleu1 = corpus_bleu(refs, cands, weights=(1, 0, 0, 0))
        bleu4 = corpus_bleu(refs, cands)
    print(json.dumps({
        "bleu1": float(bleu1), "bleu4": float(bleu4),
        "rouge_l": sum(rouge_l(c, r) for c, r in zip(cands, refs)) / len(cands),
        "cider": cider_d(cands, refs),
    }))


if __name__ == "__main__":
    main()
